#include "midimotion/io/bvh.h"

#include <cmath>

#include "midimotion/core/limits.h"
#include "mocap_text.h"

namespace midimotion::io {

namespace {

using detail::at_line;

bool channel_from(std::string_view s, Channel& c) {
  static const std::pair<const char*, Channel> table[] = {
      {"xposition", Channel::kXpos}, {"yposition", Channel::kYpos}, {"zposition", Channel::kZpos},
      {"xrotation", Channel::kXrot}, {"yrotation", Channel::kYrot}, {"zrotation", Channel::kZrot}};
  for (const auto& [n, ch] : table)
    if (detail::iequals(s, n)) {
      c = ch;
      return true;
    }
  return false;
}

}  // namespace

Clip parse_bvh(const std::string& text, const std::string& name, const BvhOptions& options) {
  const auto lines = detail::split_lines(text);
  Clip clip;
  Skeleton& sk = clip.skeleton;
  sk.source = name;
  std::vector<std::string_view> tok;
  std::size_t i = 0;
  auto next_nonblank = [&]() {
    while (i < lines.size()) {
      detail::split_tokens(lines[i], tok);
      if (!tok.empty()) return true;
      ++i;
    }
    return false;
  };
  auto lineno = [&]() { return static_cast<std::int64_t>(i + 1); };
  if (!next_nonblank() || !detail::iequals(tok[0], "HIERARCHY"))
    throw core::Error(core::ErrorKind::kNotFormat, "expected 'HIERARCHY' as the first word of a BVH file",
                      at_line(name, next_nonblank() ? lineno() : 1));
  ++i;
  std::vector<int> stack;  // open joints
  int pending = -2;        // joint waiting for its '{' (-2 none)
  int channels = 0;
  bool seen_root = false;
  auto expect_open = [&](int j) { pending = j; };
  for (; next_nonblank(); ++i) {
    std::string_view head = tok[0];
    if (pending != -2) {
      if (head != "{")
        throw core::Error(core::ErrorKind::kCorrupt, "expected '{' after the joint's name, got '" + std::string(head) + "'",
                          at_line(name, lineno()));
      stack.push_back(pending);
      pending = -2;
      if (tok.size() > 1)
        throw core::Error(core::ErrorKind::kCorrupt, "expected nothing after '{'", at_line(name, lineno()));
      continue;
    }
    if (detail::iequals(head, "ROOT") || detail::iequals(head, "JOINT")) {
      const bool root = detail::iequals(head, "ROOT");
      if (root && seen_root)
        throw core::Error(core::ErrorKind::kUnsupported, "a second ROOT: only one skeleton per file is read",
                          at_line(name, lineno()));
      if (!root && stack.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "expected ROOT before any JOINT", at_line(name, lineno()));
      if (root && !stack.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "ROOT inside another joint", at_line(name, lineno()));
      // The name is the rest of the line ('{' on the same line is allowed).
      std::string_view rest = detail::trim(detail::trim(lines[i]).substr(head.size()));
      bool open_here = false;
      if (!rest.empty() && rest.back() == '{') {
        rest = detail::trim(rest.substr(0, rest.size() - 1));
        open_here = true;
      }
      if (rest.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "expected a joint name", at_line(name, lineno()));
      Joint j;
      j.name = std::string(rest);
      j.parent = stack.empty() ? -1 : stack.back();
      sk.joints.push_back(j);
      seen_root = true;
      const int idx = static_cast<int>(sk.joints.size()) - 1;
      if (open_here) stack.push_back(idx); else expect_open(idx);
    } else if (detail::iequals(head, "End")) {
      if (stack.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "End Site outside a joint", at_line(name, lineno()));
      Joint j;
      j.end_site = true;
      j.parent = stack.back();
      j.name = sk.joints[static_cast<std::size_t>(stack.back())].name + "_End";
      sk.joints.push_back(j);
      const int idx = static_cast<int>(sk.joints.size()) - 1;
      if (tok.back() == "{" || (tok.back().size() > 1 && tok.back().back() == '{')) stack.push_back(idx);
      else expect_open(idx);
    } else if (detail::iequals(head, "OFFSET")) {
      if (stack.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "OFFSET outside a joint", at_line(name, lineno()));
      if (tok.size() != 4)
        throw core::Error(core::ErrorKind::kCorrupt,
                          "expected 'OFFSET x y z' (3 numbers), got " + std::to_string(tok.size() - 1),
                          at_line(name, lineno(), "OFFSET"));
      core::Vec3 o;
      for (int k = 0; k < 3; ++k)
        if (!detail::parse_double(tok[static_cast<std::size_t>(k + 1)], o[k]) || !std::isfinite(o[k]))
          throw core::Error(core::ErrorKind::kCorrupt,
                            "expected a number, got '" + std::string(tok[static_cast<std::size_t>(k + 1)]) + "'",
                            at_line(name, lineno(), "OFFSET"));
      sk.joints[static_cast<std::size_t>(stack.back())].offset = o;
    } else if (detail::iequals(head, "CHANNELS")) {
      if (stack.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "CHANNELS outside a joint", at_line(name, lineno()));
      Joint& j = sk.joints[static_cast<std::size_t>(stack.back())];
      if (j.end_site)
        throw core::Error(core::ErrorKind::kCorrupt, "an End Site has no CHANNELS", at_line(name, lineno()));
      double count = 0;
      if (tok.size() < 2 || !detail::parse_double(tok[1], count) || count < 0 || count > 6 ||
          count != std::floor(count))
        throw core::Error(core::ErrorKind::kCorrupt, "expected 'CHANNELS n' with n from 0 to 6",
                          at_line(name, lineno(), "CHANNELS"));
      if (tok.size() != static_cast<std::size_t>(count) + 2)
        throw core::Error(core::ErrorKind::kCorrupt,
                          "CHANNELS says " + std::to_string(static_cast<int>(count)) + " channels but names " +
                              std::to_string(tok.size() - 2),
                          at_line(name, lineno(), "CHANNELS"));
      j.channels.clear();
      for (std::size_t k = 2; k < tok.size(); ++k) {
        Channel c;
        if (!channel_from(tok[k], c))
          throw core::Error(core::ErrorKind::kCorrupt,
                            "expected a channel name (Xposition ... Zrotation), got '" + std::string(tok[k]) + "'",
                            at_line(name, lineno(), "CHANNELS"));
        j.channels.push_back(c);
      }
      j.first_channel = channels;
      channels += static_cast<int>(j.channels.size());
    } else if (head == "}") {
      if (stack.empty())
        throw core::Error(core::ErrorKind::kCorrupt, "'}' without an open joint", at_line(name, lineno()));
      stack.pop_back();
    } else if (head == "{") {
      throw core::Error(core::ErrorKind::kCorrupt, "unexpected '{'", at_line(name, lineno()));
    } else if (detail::iequals(head, "MOTION")) {
      break;
    } else {
      throw core::Error(core::ErrorKind::kCorrupt,
                        "expected ROOT, JOINT, End Site, OFFSET, CHANNELS, '}' or MOTION, got '" +
                            std::string(head) + "'",
                        at_line(name, lineno()));
    }
  }
  if (i >= lines.size())
    throw core::Error(core::ErrorKind::kCorrupt, "the file ends before MOTION", at_line(name, lineno()));
  if (!stack.empty() || pending != -2)
    throw core::Error(core::ErrorKind::kCorrupt, "MOTION before every joint's '}'", at_line(name, lineno()));
  if (sk.joints.empty())
    throw core::Error(core::ErrorKind::kCorrupt, "the hierarchy has no joints", at_line(name, lineno()));
  ++i;
  // "Frames: N" and "Frame Time: T" (the colon may touch the number).
  auto header_value = [&](const char* what, const char* label) -> double {
    if (!next_nonblank())
      throw core::Error(core::ErrorKind::kCorrupt, std::string("expected '") + what + "'", at_line(name, lineno()));
    std::string_view l = detail::trim(lines[i]);
    const std::size_t colon = l.find(':');
    std::string key = colon == std::string_view::npos ? std::string() : detail::lower(detail::trim(l.substr(0, colon)));
    std::string collapsed;
    for (char c : key)
      if (c != ' ' && c != '\t') collapsed += c;
    double v = 0;
    if (colon == std::string_view::npos || collapsed != label ||
        !detail::parse_double(detail::trim(l.substr(colon + 1)), v))
      throw core::Error(core::ErrorKind::kCorrupt,
                        std::string("expected '") + what + "', got '" + std::string(l) + "'",
                        at_line(name, lineno(), what));
    ++i;
    return v;
  };
  const std::int64_t frames_line = lineno();
  const double frames_d = header_value("Frames: N", "frames");
  const auto frames = core::to_integer<Eigen::Index>(frames_d, core::ErrorKind::kCorrupt,
                                                     at_line(name, frames_line, "Frames"), "frame count", 0,
                                                     core::kMaxFrames);
  // A frame is `channels` numbers, each at least one character and a separator.
  const std::size_t left =
      i < lines.size() ? text.size() - static_cast<std::size_t>(lines[i].data() - text.data()) : 0;
  const std::uint64_t room = channels > 0 ? (left + 1) / (2 * static_cast<std::uint64_t>(channels)) : 0;
  if (channels > 0 && static_cast<std::uint64_t>(frames) > room)
    throw core::Error(core::ErrorKind::kCorrupt,
                      "the header says " + std::to_string(frames) + " frames but the file has room for at most " +
                          std::to_string(room) + " (" + std::to_string(left) + " bytes follow, " +
                          std::to_string(channels) + " channels a frame)",
                      at_line(name, frames_line, "Frames"));
  const std::int64_t time_line = lineno();
  clip.frame_time = header_value("Frame Time: T", "frametime");
  if (!(clip.frame_time > 0) || !std::isfinite(clip.frame_time))
    throw core::Error(core::ErrorKind::kCorrupt, "expected a frame time > 0 seconds", at_line(name, time_line, "Frame Time"));
  core::check_frame_rate(1.0 / clip.frame_time, core::ErrorKind::kCorrupt, at_line(name, time_line, "Frame Time"));
  core::check_duration(static_cast<double>(frames) * clip.frame_time, core::ErrorKind::kCorrupt,
                       at_line(name, time_line, "Frame Time"));
  // Rows grow with what is read; the declared count only bounds the loop.
  std::vector<double> values;
  std::vector<double> row(static_cast<std::size_t>(channels));
  Eigen::Index f = 0;
  for (; f < frames; ++f, ++i) {
    if (!next_nonblank())
      throw core::Error(core::ErrorKind::kCorrupt,
                        "the header says " + std::to_string(frames) + " frames but the file has " + std::to_string(f),
                        at_line(name, static_cast<std::int64_t>(lines.size()), "Frames"));
    if (static_cast<int>(tok.size()) != channels)
      throw core::Error(core::ErrorKind::kCorrupt,
                        "frame " + std::to_string(f) + ": expected " + std::to_string(channels) +
                            " values (one per channel), got " + std::to_string(tok.size()),
                        at_line(name, lineno()));
    for (int c = 0; c < channels; ++c) {
      if (!detail::parse_double(tok[static_cast<std::size_t>(c)], row[static_cast<std::size_t>(c)]) ||
          !std::isfinite(row[static_cast<std::size_t>(c)]))
        throw core::Error(core::ErrorKind::kCorrupt,
                          "frame " + std::to_string(f) + ": expected a number, got '" +
                              std::string(tok[static_cast<std::size_t>(c)]) + "'",
                          at_line(name, lineno()));
    }
    values.insert(values.end(), row.begin(), row.end());
  }
  clip.values = Eigen::Map<const core::RowMatrix>(values.data(), frames, channels);
  if (next_nonblank()) {
    core::Warning w;
    w.message = "lines after the " + std::to_string(frames) + " declared frames are ignored";
    w.where = at_line(name, lineno());
    clip.warnings.push_back(w);
  }
  sk.up = core::Vec3::UnitY();
  if (options.metres_per_unit > 0) {
    sk.metres_per_unit = options.metres_per_unit;
    sk.units_note = "given";
  } else {
    const double e = sk.rest_extent();
    char tall_buf[64];
    std::snprintf(tall_buf, sizeof tall_buf, " (rest figure %.4g units tall)", e);
    const std::string tall = tall_buf;
    if (e <= 5.0) {
      sk.metres_per_unit = 1.0;
      sk.units_note = "metres" + tall;
    } else if (e <= 40.0) {
      sk.metres_per_unit = 0.0254 / 0.45;
      sk.units_note = "CMU ASF units, inches x 0.45" + tall;
    } else if (e <= 100.0) {
      sk.metres_per_unit = 0.0254;
      sk.units_note = "inches" + tall;
    } else if (e <= 400.0) {
      sk.metres_per_unit = 0.01;
      sk.units_note = "centimetres" + tall;
    } else {
      sk.metres_per_unit = 0.001;
      sk.units_note = "millimetres" + tall;
    }
  }
  sk.validate();
  return clip;
}

Clip read_bvh(const std::string& path, const BvhOptions& options) {
  return parse_bvh(detail::read_text_file(path), path, options);
}

}  // namespace midimotion::io
