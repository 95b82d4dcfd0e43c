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

// Reads a BVH file line by line: the HIERARCHY into the clip's skeleton, the
// MOTION header, then the frames. `i` is the current line (0-based) and `tok`
// its tokens.
class BvhReader {
 public:
  BvhReader(const std::string& text, const std::string& name, Clip& clip)
      : text_(text), name_(name), lines_(detail::split_lines(text)), clip_(clip), sk_(clip.skeleton) {}

  void read_hierarchy();
  // Reads "Frames:" and "Frame Time:" into the clip; returns the frame count.
  Eigen::Index read_motion_header();
  void read_frames(Eigen::Index frames);
  void warn_trailing_lines(Eigen::Index frames);

 private:
  // Moves i_ to the next line with a token (tokens in tok_); false at the end.
  bool next_nonblank() {
    while (i_ < lines_.size()) {
      detail::split_tokens(lines_[i_], tok_);
      if (!tok_.empty()) return true;
      ++i_;
    }
    return false;
  }
  std::int64_t lineno() const { return static_cast<std::int64_t>(i_ + 1); }
  [[noreturn]] void corrupt(const std::string& msg) const {
    throw core::Error(core::ErrorKind::kCorrupt, msg, at_line(name_, lineno()));
  }
  void read_joint(std::string_view head);
  void read_end_site();
  void read_offset();
  void read_channels();
  double header_value(const char* what, const char* label);

  const std::string& text_;
  const std::string& name_;
  const std::vector<std::string_view> lines_;
  Clip& clip_;
  Skeleton& sk_;
  std::vector<std::string_view> tok_;
  std::size_t i_ = 0;
  std::vector<int> stack_;  // open joints
  int pending_ = -2;        // joint waiting for its '{' (-2 none)
  int channels_ = 0;        // channels of the joints so far
  bool seen_root_ = false;
};

void BvhReader::read_hierarchy() {
  if (!next_nonblank() || !detail::iequals(tok_[0], "HIERARCHY"))
    throw core::Error(core::ErrorKind::kNotFormat, "expected 'HIERARCHY' as the first word of a BVH file",
                      at_line(name_, next_nonblank() ? lineno() : 1));
  ++i_;
  for (; next_nonblank(); ++i_) {
    std::string_view head = tok_[0];
    if (pending_ != -2) {
      if (head != "{") corrupt("expected '{' after the joint's name, got '" + std::string(head) + "'");
      stack_.push_back(pending_);
      pending_ = -2;
      if (tok_.size() > 1) corrupt("expected nothing after '{'");
      continue;
    }
    if (detail::iequals(head, "ROOT") || detail::iequals(head, "JOINT")) {
      read_joint(head);
    } else if (detail::iequals(head, "End")) {
      read_end_site();
    } else if (detail::iequals(head, "OFFSET")) {
      read_offset();
    } else if (detail::iequals(head, "CHANNELS")) {
      read_channels();
    } else if (head == "}") {
      if (stack_.empty()) corrupt("'}' without an open joint");
      stack_.pop_back();
    } else if (head == "{") {
      corrupt("unexpected '{'");
    } else if (detail::iequals(head, "MOTION")) {
      break;
    } else {
      corrupt("expected ROOT, JOINT, End Site, OFFSET, CHANNELS, '}' or MOTION, got '" + std::string(head) + "'");
    }
  }
  if (i_ >= lines_.size()) corrupt("the file ends before MOTION");
  if (!stack_.empty() || pending_ != -2) corrupt("MOTION before every joint's '}'");
  if (sk_.joints.empty()) corrupt("the hierarchy has no joints");
  ++i_;
}

void BvhReader::read_joint(std::string_view head) {
  const bool root = detail::iequals(head, "ROOT");
  if (root && seen_root_)
    throw core::Error(core::ErrorKind::kUnsupported, "a second ROOT: only one skeleton per file is read",
                      at_line(name_, lineno()));
  if (!root && stack_.empty()) corrupt("expected ROOT before any JOINT");
  if (root && !stack_.empty()) corrupt("ROOT inside another joint");
  // The name is the rest of the line ('{' on the same line is allowed).
  std::string_view rest = detail::trim(detail::trim(lines_[i_]).substr(head.size()));
  bool open_here = false;
  if (!rest.empty() && rest.back() == '{') {
    rest = detail::trim(rest.substr(0, rest.size() - 1));
    open_here = true;
  }
  if (rest.empty()) corrupt("expected a joint name");
  Joint j;
  j.name = std::string(rest);
  j.parent = stack_.empty() ? -1 : stack_.back();
  sk_.joints.push_back(j);
  seen_root_ = true;
  const int idx = static_cast<int>(sk_.joints.size()) - 1;
  if (open_here) stack_.push_back(idx); else pending_ = idx;
}

void BvhReader::read_end_site() {
  if (stack_.empty()) corrupt("End Site outside a joint");
  Joint j;
  j.end_site = true;
  j.parent = stack_.back();
  j.name = sk_.joints[static_cast<std::size_t>(stack_.back())].name + "_End";
  sk_.joints.push_back(j);
  const int idx = static_cast<int>(sk_.joints.size()) - 1;
  if (tok_.back() == "{" || (tok_.back().size() > 1 && tok_.back().back() == '{')) stack_.push_back(idx);
  else pending_ = idx;
}

void BvhReader::read_offset() {
  if (stack_.empty()) corrupt("OFFSET outside a joint");
  if (tok_.size() != 4)
    throw core::Error(core::ErrorKind::kCorrupt,
                      "expected 'OFFSET x y z' (3 numbers), got " + std::to_string(tok_.size() - 1),
                      at_line(name_, lineno(), "OFFSET"));
  core::Vec3 o;
  for (int k = 0; k < 3; ++k)
    if (!detail::parse_double(tok_[static_cast<std::size_t>(k + 1)], o[k]) || !std::isfinite(o[k]))
      throw core::Error(core::ErrorKind::kCorrupt,
                        "expected a number, got '" + std::string(tok_[static_cast<std::size_t>(k + 1)]) + "'",
                        at_line(name_, lineno(), "OFFSET"));
  sk_.joints[static_cast<std::size_t>(stack_.back())].offset = o;
}

void BvhReader::read_channels() {
  if (stack_.empty()) corrupt("CHANNELS outside a joint");
  Joint& j = sk_.joints[static_cast<std::size_t>(stack_.back())];
  if (j.end_site) corrupt("an End Site has no CHANNELS");
  double count = 0;
  if (tok_.size() < 2 || !detail::parse_double(tok_[1], count) || count < 0 || count > 6 ||
      count != std::floor(count))
    throw core::Error(core::ErrorKind::kCorrupt, "expected 'CHANNELS n' with n from 0 to 6",
                      at_line(name_, lineno(), "CHANNELS"));
  if (tok_.size() != static_cast<std::size_t>(count) + 2)
    throw core::Error(core::ErrorKind::kCorrupt,
                      "CHANNELS says " + std::to_string(static_cast<int>(count)) + " channels but names " +
                          std::to_string(tok_.size() - 2),
                      at_line(name_, lineno(), "CHANNELS"));
  j.channels.clear();
  for (std::size_t k = 2; k < tok_.size(); ++k) {
    Channel c;
    if (!channel_from(tok_[k], c))
      throw core::Error(core::ErrorKind::kCorrupt,
                        "expected a channel name (Xposition ... Zrotation), got '" + std::string(tok_[k]) + "'",
                        at_line(name_, lineno(), "CHANNELS"));
    j.channels.push_back(c);
  }
  j.first_channel = channels_;
  channels_ += static_cast<int>(j.channels.size());
}

// "Frames: N" and "Frame Time: T" (the colon may touch the number).
double BvhReader::header_value(const char* what, const char* label) {
  if (!next_nonblank())
    throw core::Error(core::ErrorKind::kCorrupt, std::string("expected '") + what + "'", at_line(name_, lineno()));
  std::string_view l = detail::trim(lines_[i_]);
  const std::size_t colon = l.find(':');
  std::string key = colon == std::string_view::npos ? std::string() : detail::lower(detail::trim(l.substr(0, colon)));
  std::string collapsed;
  for (char c : key)
    if (c != ' ' && c != '\t') collapsed += c;
  double v = 0;
  if (colon == std::string_view::npos || collapsed != label ||
      !detail::parse_double(detail::trim(l.substr(colon + 1)), v))
    throw core::Error(core::ErrorKind::kCorrupt, std::string("expected '") + what + "', got '" + std::string(l) + "'",
                      at_line(name_, lineno(), what));
  ++i_;
  return v;
}

Eigen::Index BvhReader::read_motion_header() {
  const std::int64_t frames_line = lineno();
  const double frames_d = header_value("Frames: N", "frames");
  const auto frames = core::to_integer<Eigen::Index>(frames_d, core::ErrorKind::kCorrupt,
                                                     at_line(name_, frames_line, "Frames"), "frame count", 0,
                                                     core::kMaxFrames);
  // A frame is `channels` numbers, each at least one character and a separator.
  const std::size_t left =
      i_ < lines_.size() ? text_.size() - static_cast<std::size_t>(lines_[i_].data() - text_.data()) : 0;
  const std::uint64_t room = channels_ > 0 ? (left + 1) / (2 * static_cast<std::uint64_t>(channels_)) : 0;
  if (channels_ > 0 && static_cast<std::uint64_t>(frames) > room)
    throw core::Error(core::ErrorKind::kCorrupt,
                      "the header says " + std::to_string(frames) + " frames but the file has room for at most " +
                          std::to_string(room) + " (" + std::to_string(left) + " bytes follow, " +
                          std::to_string(channels_) + " channels a frame)",
                      at_line(name_, frames_line, "Frames"));
  const std::int64_t time_line = lineno();
  clip_.frame_time = header_value("Frame Time: T", "frametime");
  if (!(clip_.frame_time > 0) || !std::isfinite(clip_.frame_time))
    throw core::Error(core::ErrorKind::kCorrupt, "expected a frame time > 0 seconds",
                      at_line(name_, time_line, "Frame Time"));
  core::check_frame_rate(1.0 / clip_.frame_time, core::ErrorKind::kCorrupt, at_line(name_, time_line, "Frame Time"));
  core::check_duration(static_cast<double>(frames) * clip_.frame_time, core::ErrorKind::kCorrupt,
                       at_line(name_, time_line, "Frame Time"));
  return frames;
}

void BvhReader::read_frames(Eigen::Index frames) {
  const int channels = channels_;
  // Rows grow with what is read; the declared count only bounds the loop.
  std::vector<double> values;
  std::vector<double> row(static_cast<std::size_t>(channels));
  Eigen::Index f = 0;
  for (; f < frames; ++f, ++i_) {
    if (!next_nonblank())
      throw core::Error(core::ErrorKind::kCorrupt,
                        "the header says " + std::to_string(frames) + " frames but the file has " + std::to_string(f),
                        at_line(name_, static_cast<std::int64_t>(lines_.size()), "Frames"));
    if (static_cast<int>(tok_.size()) != channels)
      corrupt("frame " + std::to_string(f) + ": expected " + std::to_string(channels) +
              " values (one per channel), got " + std::to_string(tok_.size()));
    for (int c = 0; c < channels; ++c) {
      if (!detail::parse_double(tok_[static_cast<std::size_t>(c)], row[static_cast<std::size_t>(c)]) ||
          !std::isfinite(row[static_cast<std::size_t>(c)]))
        corrupt("frame " + std::to_string(f) + ": expected a number, got '" +
                std::string(tok_[static_cast<std::size_t>(c)]) + "'");
    }
    values.insert(values.end(), row.begin(), row.end());
  }
  clip_.values = Eigen::Map<const core::RowMatrix>(values.data(), frames, channels);
}

void BvhReader::warn_trailing_lines(Eigen::Index frames) {
  if (next_nonblank()) {
    core::Warning w;
    w.message = "lines after the " + std::to_string(frames) + " declared frames are ignored";
    w.where = at_line(name_, lineno());
    clip_.warnings.push_back(w);
  }
}

// Metres per file unit: given, or guessed from the rest figure's height.
void choose_units(Skeleton& sk, const BvhOptions& options) {
  if (options.metres_per_unit > 0) {
    sk.metres_per_unit = options.metres_per_unit;
    sk.units_note = "given";
    return;
  }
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

}  // namespace

Clip parse_bvh(const std::string& text, const std::string& name, const BvhOptions& options) {
  Clip clip;
  clip.skeleton.source = name;
  BvhReader reader(text, name, clip);
  reader.read_hierarchy();
  const Eigen::Index frames = reader.read_motion_header();
  reader.read_frames(frames);
  reader.warn_trailing_lines(frames);
  clip.skeleton.up = core::Vec3::UnitY();
  choose_units(clip.skeleton, options);
  clip.skeleton.validate();
  return clip;
}

Clip read_bvh(const std::string& path, const BvhOptions& options) {
  return parse_bvh(core::read_file(path), path, options);
}

}  // namespace midimotion::io
