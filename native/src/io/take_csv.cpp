#include "midimotion/io/take_csv.h"

#include <algorithm>
#include <cmath>

#include "midimotion/core/limits.h"
#include "mocap_text.h"

namespace midimotion::io {

namespace {

constexpr const char* kHeader = "time,left_x,left_y,left_z,right_x,right_y,right_z";

bool valid_key(const std::string& key) {
  if (key.empty()) return false;
  for (char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

double metadata_number(const TakeMetadata& md, const std::string& key, const std::string& name,
                       std::int64_t line, double fallback) {
  auto it = md.find(key);
  if (it == md.end()) return fallback;
  double v = 0.0;
  if (!detail::parse_double(detail::trim(it->second), v) || !std::isfinite(v))
    throw core::Error(core::ErrorKind::kCorrupt,
                      "expected a finite number for '" + key + "', got '" + it->second + "'",
                      detail::at_line(name, line, key));
  return v;
}

using detail::at_line;
using KeyLines = std::map<std::string, std::int64_t>;  // metadata key -> its 1-based line

// The '# key: value' metadata and comments before the header, into
// out.metadata; returns the index of the first other line.
std::size_t read_metadata(const std::vector<std::string_view>& lines, TakeCsv& out, KeyLines& key_line) {
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const std::string_view l = detail::trim(lines[i]);
    if (l.empty()) continue;
    if (l.front() != '#') break;
    const std::string_view body = detail::trim(l.substr(1));
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) continue;  // a plain comment
    const std::string key(detail::trim(body.substr(0, colon)));
    if (!valid_key(key)) continue;  // prose with a colon, not metadata
    out.metadata[key] = std::string(detail::trim(body.substr(colon + 1)));
    key_line[key] = static_cast<std::int64_t>(i + 1);
  }
  return i;
}

// The header line i, tolerating spaces around the names.
void check_header(const std::vector<std::string_view>& lines, std::size_t i, const std::string& name) {
  if (i >= lines.size())
    throw core::Error(core::ErrorKind::kNotFormat, std::string("no header line; expected '") + kHeader + "'",
                      at_line(name, static_cast<std::int64_t>(lines.size())));
  std::string compact;
  for (char c : lines[i])
    if (!detail::is_space(c)) compact += c;
  if (compact.size() >= 3 && static_cast<unsigned char>(compact[0]) == 0xEF) compact.erase(0, 3);  // BOM
  if (compact != kHeader)
    throw core::Error(core::ErrorKind::kNotFormat,
                      std::string("expected the header '") + kHeader + "', got '" +
                          std::string(detail::trim(lines[i])) + "'",
                      at_line(name, static_cast<std::int64_t>(i + 1), "header"));
}

// The data rows: times (increasing), 6 positions per row, the line of each row.
struct CsvRows {
  std::vector<double> t;
  std::vector<double> v;
  std::vector<std::int64_t> line;
};

// One data line l into its 7 numbers.
void parse_row(std::string_view l, std::int64_t lineno, const std::string& name, double (&row)[7]) {
  static const char* kColumns[7] = {"time", "left_x", "left_y", "left_z", "right_x", "right_y", "right_z"};
  std::size_t start = 0;
  int col = 0;
  while (true) {
    const std::size_t comma = l.find(',', start);
    const std::string_view cell =
        detail::trim(l.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (col >= 7) throw core::Error(core::ErrorKind::kCorrupt, "expected 7 columns, got more", at_line(name, lineno));
    if (!detail::parse_double(cell, row[col]))
      throw core::Error(core::ErrorKind::kCorrupt, "expected a number, got '" + std::string(cell) + "'",
                        at_line(name, lineno, kColumns[col]));
    if (!std::isfinite(row[col]))
      throw core::Error(core::ErrorKind::kCorrupt, "expected a finite number, got '" + std::string(cell) + "'",
                        at_line(name, lineno, kColumns[col]));
    ++col;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (col != 7)
    throw core::Error(core::ErrorKind::kCorrupt, "expected 7 columns, got " + std::to_string(col),
                      at_line(name, lineno));
}

CsvRows read_rows(const std::vector<std::string_view>& lines, std::size_t i, const std::string& name) {
  CsvRows rows;
  for (; i < lines.size(); ++i) {
    const std::string_view l = detail::trim(lines[i]);
    if (l.empty()) continue;
    const auto lineno = static_cast<std::int64_t>(i + 1);
    double row[7];
    parse_row(l, lineno, name, row);
    if (!rows.t.empty() && !(row[0] > rows.t.back()))
      throw core::Error(core::ErrorKind::kCorrupt,
                        "expected a time after the previous row's " + detail::format_double(rows.t.back()) +
                            " s, got " + detail::format_double(row[0]),
                        at_line(name, lineno, "time"));
    rows.t.push_back(row[0]);
    rows.v.insert(rows.v.end(), row + 1, row + 7);
    rows.line.push_back(lineno);
  }
  return rows;
}

// The '# fps' metadata, or 1 / the median interval between rows.
double take_fps(TakeCsv& out, KeyLines& key_line, const std::vector<double>& t, const std::string& name) {
  const auto n = static_cast<Eigen::Index>(t.size());
  const std::int64_t fps_line = key_line.count("fps") ? key_line["fps"] : -1;
  double fps = metadata_number(out.metadata, "fps", name, fps_line, 0.0);
  if (out.metadata.count("fps")) core::check_frame_rate(fps, core::ErrorKind::kCorrupt, at_line(name, fps_line, "fps"));
  if (fps <= 0.0) {
    if (n < 2)
      throw core::Error(core::ErrorKind::kInvalidData, "a take with fewer than 2 rows needs an '# fps: N' line",
                        at_line(name, -1, "fps"));
    std::vector<double> d(static_cast<std::size_t>(n - 1));
    for (Eigen::Index k = 1; k < n; ++k) d[static_cast<std::size_t>(k - 1)] = t[k] - t[k - 1];
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    fps = 1.0 / d[d.size() / 2];
    core::check_frame_rate(fps, core::ErrorKind::kInvalidData, at_line(name, -1, "time (median row interval)"));
  }
  return fps;
}

// The rows as the take's frames: copied when on the take's uniform grid,
// else linearly resampled (and out.metadata["resampled"] says so).
void fill_frames(const CsvRows& rows, const std::string& name, TakeCsv& out) {
  core::Take& take = out.take;
  const std::vector<double>& t = rows.t;
  const std::vector<double>& v = rows.v;
  const auto n = static_cast<Eigen::Index>(t.size());
  const double fps = take.fps;
  bool uniform = true;
  for (Eigen::Index k = 0; k < n && uniform; ++k)
    uniform = std::abs(t[k] - (take.start_s + static_cast<double>(k) / fps)) <= 0.05 / fps;
  if (uniform) {
    take.left.resize(n, 3);
    take.right.resize(n, 3);
    for (Eigen::Index k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) {
        take.left(k, a) = v[static_cast<std::size_t>(k * 6 + a)];
        take.right(k, a) = v[static_cast<std::size_t>(k * 6 + 3 + a)];
      }
    return;
  }
  const double span = t.back() - t.front();
  const auto m = core::frame_count(span, fps, core::ErrorKind::kInvalidData,
                                   at_line(name, rows.line.back(), "time (resampled at the take's fps)"));
  take.left.resize(m, 3);
  take.right.resize(m, 3);
  Eigen::Index k = 0;
  for (Eigen::Index f = 0; f < m; ++f) {
    const double tf = take.start_s + static_cast<double>(f) / fps;
    while (k + 2 < n && t[k + 1] <= tf) ++k;
    const double w = std::clamp((tf - t[k]) / (t[k + 1] - t[k]), 0.0, 1.0);
    for (int a = 0; a < 6; ++a) {
      const double x =
          v[static_cast<std::size_t>(k * 6 + a)] * (1 - w) + v[static_cast<std::size_t>((k + 1) * 6 + a)] * w;
      if (a < 3) take.left(f, a) = x; else take.right(f, a - 3) = x;
    }
  }
  out.metadata["resampled"] = "irregular times";
}

// An arm length from the metadata (0 = unknown when absent): a finite
// number >= 0, else an error at its line.
double arm_length(const TakeCsv& out, const KeyLines& key_line, const std::string& key, const std::string& name) {
  const auto at = key_line.find(key);
  const std::int64_t line = at != key_line.end() ? at->second : -1;
  const double v = metadata_number(out.metadata, key, name, line, 0.0);
  if (v < 0.0) throw core::Error(core::ErrorKind::kInvalidData, "must be >= 0 m, got " + out.metadata.at(key),
                                 detail::at_line(name, line, key));
  return v;
}

}  // namespace

const char* take_csv_header() { return kHeader; }

TakeCsv parse_take_csv(const std::string& text, const std::string& name) {
  const auto lines = detail::split_lines(text);
  TakeCsv out;
  KeyLines key_line;
  const std::size_t header = read_metadata(lines, out, key_line);
  check_header(lines, header, name);
  const CsvRows rows = read_rows(lines, header + 1, name);
  core::Take& take = out.take;
  take.source = name;  // the file, in any error of the checks below
  take.fps = take_fps(out, key_line, rows.t, name);
  take.left_arm_length = arm_length(out, key_line, "left_arm_length", name);
  take.right_arm_length = arm_length(out, key_line, "right_arm_length", name);
  take.start_s = rows.t.empty() ? 0.0 : rows.t[0];
  fill_frames(rows, name, out);
  take.validate();
  if (out.metadata.count("source")) take.source = out.metadata["source"];  // where the take came from
  return out;
}

TakeCsv read_take_csv(const std::string& path) {
  const std::string text = core::read_file(path);
  TakeCsv out = parse_take_csv(text, path);
  return out;
}

std::string format_take_csv(const core::Take& take, const TakeMetadata& metadata) {
  take.validate();
  std::string s;
  s.reserve(static_cast<std::size_t>(take.frames()) * 140 + 256);
  auto meta = [&s](const std::string& k, const std::string& v) { s += "# " + k + ": " + v + "\n"; };
  meta("fps", detail::format_double(take.fps));
  meta("left_arm_length", detail::format_double(take.left_arm_length));
  meta("right_arm_length", detail::format_double(take.right_arm_length));
  for (const auto& [k, v] : metadata) {
    if (k == "fps" || k == "left_arm_length" || k == "right_arm_length" || k == "source") continue;
    core::Location where;
    where.field = k;
    if (!valid_key(k))
      throw core::Error(core::ErrorKind::kInvalidArgument,
                        "metadata keys are letters, digits, '_', '.' or '-'", where);
    if (v.find_first_of("\r\n") != std::string::npos)
      throw core::Error(core::ErrorKind::kInvalidArgument, "metadata values must be one line", where);
    meta(k, v);
  }
  std::string source = take.source;
  if (source.empty()) {
    auto it = metadata.find("source");
    if (it != metadata.end()) source = it->second;
  }
  for (char& c : source)
    if (c == '\r' || c == '\n') c = ' ';
  if (!source.empty()) meta("source", source);
  s += kHeader;
  s += '\n';
  for (Eigen::Index k = 0; k < take.frames(); ++k) {
    s += detail::format_double(take.start_s + static_cast<double>(k) / take.fps);
    for (int a = 0; a < 3; ++a) {
      s += ',';
      s += detail::format_double(take.left(k, a));
    }
    for (int a = 0; a < 3; ++a) {
      s += ',';
      s += detail::format_double(take.right(k, a));
    }
    s += '\n';
  }
  return s;
}

void write_take_csv(const std::string& path, const core::Take& take, const TakeMetadata& metadata) {
  detail::write_text_file_atomic(path, format_take_csv(take, metadata));
}

}  // namespace midimotion::io
