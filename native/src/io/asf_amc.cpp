#include "midimotion/io/asf_amc.h"

#include <cmath>
#include <map>
#include <set>

#include "midimotion/core/limits.h"
#include "midimotion/core/math.h"
#include "mocap_text.h"

namespace midimotion::io {

namespace {

using detail::at_line;

bool dof_from(std::string_view s, Channel& c) {
  static const std::pair<const char*, Channel> table[] = {
      {"tx", Channel::kXpos}, {"ty", Channel::kYpos}, {"tz", Channel::kZpos}, {"rx", Channel::kXrot},
      {"ry", Channel::kYrot}, {"rz", Channel::kZrot}, {"l", Channel::kLength}};
  for (const auto& [n, ch] : table)
    if (detail::iequals(s, n)) {
      c = ch;
      return true;
    }
  return false;
}

struct Tok {
  std::string_view text;
  std::int64_t line;
};

// Every token of the file with its line; '#' to the end of a line is dropped.
std::vector<Tok> tokenize(const std::string& text) {
  std::vector<Tok> out;
  const auto lines = detail::split_lines(text);
  std::vector<std::string_view> t;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string_view l = lines[i];
    const std::size_t hash = l.find('#');
    if (hash != std::string_view::npos) l = l.substr(0, hash);
    detail::split_tokens(l, t, "(),");
    for (auto s : t) out.push_back({s, static_cast<std::int64_t>(i + 1)});
  }
  return out;
}

bool is_section(std::string_view s) { return !s.empty() && s.front() == ':'; }

}  // namespace

core::Mat3 acclaim_rotation(const core::Vec3& radians, const std::string& order) {
  core::Mat3 r = core::Mat3::Identity();
  if (order.size() != 3) {
    core::Location where;
    where.field = "axis";
    throw core::Error(core::ErrorKind::kInvalidArgument, "expected a rotation order like XYZ, got '" + order + "'", where);
  }
  for (char c : order) {
    int a = -1;
    if (c == 'x' || c == 'X') a = 0;
    if (c == 'y' || c == 'Y') a = 1;
    if (c == 'z' || c == 'Z') a = 2;
    if (a < 0) {
      core::Location where;
      where.field = "axis";
      throw core::Error(core::ErrorKind::kInvalidArgument, "expected a rotation order like XYZ, got '" + order + "'", where);
    }
    r = axis_rotation(a, radians[a]) * r;  // the first letter is applied first
  }
  return r;
}

const AsfBone* Asf::bone(const std::string& n) const {
  for (const auto& b : bones)
    if (b.name == n) return &b;
  return nullptr;
}

namespace {

// Reads the sections of an ASF file from its tokens into `asf`, and the
// :hierarchy into `children`. Every part advances `i` past what it read.
class AsfSections {
 public:
  AsfSections(const std::string& text, const std::string& name, Asf& asf)
      : text_(text), name_(name), toks_(tokenize(text)), n_(toks_.size()), asf_(asf) {}

  // parent bone (or "root") -> its children, in file order.
  std::map<std::string, std::vector<std::string>> children;

  void read();

 private:
  std::int64_t line_of(std::size_t k) const { return k < n_ ? toks_[k].line : (n_ ? toks_[n_ - 1].line : 1); }
  [[noreturn]] void fail(std::size_t k, const std::string& msg, const std::string& field = {}) const {
    throw core::Error(core::ErrorKind::kCorrupt, msg, at_line(name_, line_of(k), field));
  }
  double number(std::size_t k, const char* field) const {
    double v = 0;
    if (k >= n_ || !detail::parse_double(toks_[k].text, v))
      fail(k, "expected a number, got '" + std::string(k < n_ ? toks_[k].text : "end of file") + "'", field);
    return v;
  }
  std::string rest_of_line(std::int64_t key_line);
  void read_units(std::int64_t key_line);
  void read_documentation(std::int64_t key_line);
  void read_root();
  void read_bone_data();
  AsfBone read_bone();
  void read_bone_dof(AsfBone& b, std::int64_t l);
  void read_hierarchy();

  const std::string& text_;
  const std::string& name_;
  const std::vector<Tok> toks_;
  const std::size_t n_;
  Asf& asf_;
  std::size_t i_ = 0;
  std::map<std::string, std::int64_t> hierarchy_line_;  // bone -> line naming it as a child
};

void AsfSections::read() {
  bool any_section = false;
  while (i_ < n_) {
    const std::string_view t = toks_[i_].text;
    if (!is_section(t)) {
      if (!any_section)
        throw core::Error(core::ErrorKind::kNotFormat, "expected ':version' or another ':' keyword of an ASF file",
                          at_line(name_, toks_[i_].line));
      ++i_;  // stray data of an ignored section
      continue;
    }
    any_section = true;
    const std::string key = detail::lower(t);
    const std::int64_t key_line = toks_[i_].line;
    ++i_;
    if (key == ":version") {
      asf_.version = rest_of_line(key_line);
    } else if (key == ":name") {
      asf_.name = rest_of_line(key_line);
    } else if (key == ":units") {
      read_units(key_line);
    } else if (key == ":documentation") {
      read_documentation(key_line);
    } else if (key == ":root") {
      read_root();
    } else if (key == ":bonedata") {
      read_bone_data();
    } else if (key == ":hierarchy") {
      read_hierarchy();
    } else {
      // :skin and vendor sections: skip their data.
      while (i_ < n_ && !is_section(toks_[i_].text)) ++i_;
    }
  }
  if (!any_section) throw core::Error(core::ErrorKind::kNotFormat, "the file is empty", at_line(name_, 1));
}

std::string AsfSections::rest_of_line(std::int64_t key_line) {
  std::string s;
  while (i_ < n_ && toks_[i_].line == key_line) {
    s += (s.empty() ? "" : " ") + std::string(toks_[i_].text);
    ++i_;
  }
  return s;
}

void AsfSections::read_units(std::int64_t key_line) {
  while (i_ < n_ && !is_section(toks_[i_].text)) {
    const std::string u = detail::lower(toks_[i_].text);
    if (i_ + 1 >= n_) fail(i_, "expected a value after '" + u + "'", u);
    if (u == "mass") asf_.mass_unit = number(i_ + 1, "mass");
    else if (u == "length") asf_.length_unit = number(i_ + 1, "length");
    else if (u == "angle") {
      const std::string a = detail::lower(toks_[i_ + 1].text);
      if (a == "deg" || a == "degrees" || a == "degree") asf_.degrees = true;
      else if (a == "rad" || a == "radians" || a == "radian") asf_.degrees = false;
      else fail(i_ + 1, "expected 'deg' or 'rad', got '" + a + "'", "angle");
    }
    i_ += 2;
  }
  if (!(asf_.length_unit > 0) || !std::isfinite(asf_.length_unit))
    throw core::Error(core::ErrorKind::kCorrupt, "expected a length unit > 0", at_line(name_, key_line, "length"));
}

void AsfSections::read_documentation(std::int64_t key_line) {
  // Read until the next line that starts with a keyword.
  const auto lines = detail::split_lines(text_);
  std::string doc;
  while (i_ < n_ && !is_section(toks_[i_].text)) ++i_;
  const std::int64_t end_line = i_ < n_ ? toks_[i_].line : static_cast<std::int64_t>(lines.size()) + 1;
  for (std::int64_t l = key_line; l + 1 < end_line && l < static_cast<std::int64_t>(lines.size()); ++l)
    doc += std::string(detail::trim(lines[static_cast<std::size_t>(l)])) + "\n";
  asf_.documentation = doc;
}

void AsfSections::read_root() {
  while (i_ < n_ && !is_section(toks_[i_].text)) {
    const std::string k = detail::lower(toks_[i_].text);
    const std::int64_t l = toks_[i_].line;
    ++i_;
    if (k == "order") {
      asf_.root_order.clear();
      while (i_ < n_ && toks_[i_].line == l) {
        Channel c;
        if (!dof_from(toks_[i_].text, c) || c == Channel::kLength)
          fail(i_, "expected TX TY TZ RX RY RZ tokens, got '" + std::string(toks_[i_].text) + "'", "order");
        asf_.root_order.push_back(c);
        ++i_;
      }
    } else if (k == "axis") {
      if (i_ >= n_) fail(i_, "expected a rotation order", "axis");
      asf_.root_axis = std::string(toks_[i_].text);
      ++i_;
    } else if (k == "position" || k == "orientation") {
      core::Vec3 v(number(i_, k.c_str()), number(i_ + 1, k.c_str()), number(i_ + 2, k.c_str()));
      i_ += 3;
      (k == "position" ? asf_.root_position : asf_.root_orientation) = v;
    } else {
      while (i_ < n_ && toks_[i_].line == l) ++i_;  // unknown: ignore the line
    }
  }
}

void AsfSections::read_bone_data() {
  while (i_ < n_ && !is_section(toks_[i_].text)) {
    const std::size_t begin = i_;
    AsfBone b = read_bone();
    if (asf_.bone(b.name)) fail(begin, "a second bone named '" + b.name + "'", b.name);
    if (b.name == "root") fail(begin, "a bone may not be named 'root'", b.name);
    const double dn = b.direction.norm();
    if (dn > 0) b.direction /= dn;
    asf_.bones.push_back(std::move(b));
  }
}

// One "begin ... end" block of :bonedata.
AsfBone AsfSections::read_bone() {
  if (!detail::iequals(toks_[i_].text, "begin"))
    fail(i_, "expected 'begin' of a bone, got '" + std::string(toks_[i_].text) + "'");
  const std::size_t begin = i_;
  ++i_;
  AsfBone b;
  bool has_dir = false, has_len = false;
  while (true) {
    if (i_ >= n_ || is_section(toks_[i_].text)) fail(begin, "a bone's 'begin' has no 'end'");
    const std::string k = detail::lower(toks_[i_].text);
    const std::int64_t l = toks_[i_].line;
    ++i_;
    if (k == "end") break;
    if (k == "id") {
      b.id = core::to_integer<int>(number(i_, "id"), core::ErrorKind::kCorrupt, at_line(name_, line_of(i_), "id"),
                                   "bone id");
      ++i_;
    } else if (k == "name") {
      if (i_ >= n_) fail(i_, "expected a bone name", "name");
      b.name = std::string(toks_[i_].text);
      ++i_;
    } else if (k == "direction") {
      b.direction = core::Vec3(number(i_, "direction"), number(i_ + 1, "direction"), number(i_ + 2, "direction"));
      i_ += 3;
      has_dir = true;
    } else if (k == "length") {
      b.length = number(i_, "length");
      ++i_;
      has_len = true;
    } else if (k == "axis") {
      b.axis_angles = core::Vec3(number(i_, "axis"), number(i_ + 1, "axis"), number(i_ + 2, "axis"));
      i_ += 3;
      if (i_ >= n_ || toks_[i_].line != toks_[i_ - 1].line)
        fail(i_ - 1, "expected the axis rotation order after the 3 angles", "axis");
      b.axis_order = std::string(toks_[i_].text);
      ++i_;
    } else if (k == "dof") {
      read_bone_dof(b, l);
    } else if (k == "limits") {
      b.limits.clear();
      for (std::size_t d = 0; d < b.dof.size(); ++d) {
        const double lo = number(i_, "limits"), hi = number(i_ + 1, "limits");
        b.limits.emplace_back(lo, hi);
        i_ += 2;
      }
    } else {
      while (i_ < n_ && toks_[i_].line == l) ++i_;  // bodymass, cofmass, vendor keywords
    }
  }
  if (b.name.empty()) fail(begin, "a bone without a name", "name");
  if (!has_dir || !has_len) fail(begin, "bone '" + b.name + "' needs a direction and a length", b.name);
  return b;
}

void AsfSections::read_bone_dof(AsfBone& b, std::int64_t l) {
  b.dof.clear();
  while (i_ < n_ && toks_[i_].line == l) {
    Channel c;
    if (!dof_from(toks_[i_].text, c))
      fail(i_, "expected dof tokens (tx ty tz rx ry rz l), got '" + std::string(toks_[i_].text) + "'", "dof");
    b.dof.push_back(c);
    ++i_;
  }
}

void AsfSections::read_hierarchy() {
  if (i_ >= n_ || !detail::iequals(toks_[i_].text, "begin")) fail(i_, "expected 'begin' after ':hierarchy'");
  ++i_;
  while (true) {
    if (i_ >= n_ || is_section(toks_[i_].text)) fail(i_, "the hierarchy has no 'end'");
    if (detail::iequals(toks_[i_].text, "end")) {
      ++i_;
      break;
    }
    const std::int64_t l = toks_[i_].line;
    const std::string parent(toks_[i_].text);
    ++i_;
    if (parent != "root" && !hierarchy_line_.count(parent))
      throw core::Error(core::ErrorKind::kCorrupt,
                        "parent '" + parent + "' was not named as a child on an earlier line (or is not 'root')",
                        at_line(name_, l, parent));
    while (i_ < n_ && toks_[i_].line == l) {
      const std::string child(toks_[i_].text);
      if (!asf_.bone(child))
        throw core::Error(core::ErrorKind::kCorrupt, "unknown bone '" + child + "' (not in :bonedata)",
                          at_line(name_, l, child));
      if (hierarchy_line_.count(child))
        throw core::Error(core::ErrorKind::kCorrupt, "bone '" + child + "' has two parents", at_line(name_, l, child));
      hierarchy_line_[child] = l;
      children[parent].push_back(child);
      ++i_;
    }
  }
}

// acclaim_rotation, its errors as corruption of the file at `field`.
core::Mat3 joint_axis(const core::Vec3& radians, const std::string& order, const std::string& name,
                      const std::string& field) {
  try {
    return acclaim_rotation(radians, order);
  } catch (const core::Error& e) {
    throw core::Error(core::ErrorKind::kCorrupt, e.message(), at_line(name, -1, field));
  }
}

// The joint of one bone (its channels, axis, offset from its parent bone).
Joint bone_joint(const Asf& asf, const AsfBone& b, const std::map<std::string, std::size_t>& bone_index, int pj,
                 double rad, const std::string& name) {
  Joint j;
  j.name = b.name;
  j.parent = pj;
  if (pj > 0) {
    const AsfBone& p = asf.bones[bone_index.at(b.parent)];
    j.offset = p.direction * p.length;
  }
  j.channels = b.dof;
  j.euler = EulerConvention::kAppliedInOrder;
  j.translation = TranslationMode::kAdd;
  j.axis = joint_axis(b.axis_angles * rad, b.axis_order, name, b.name);
  return j;
}

// Builds asf.skeleton's joints parent-first (depth first in hierarchy order),
// with an end site after each leaf bone, and numbers their channels.
void build_joints(Asf& asf, const std::map<std::string, std::vector<std::string>>& children,
                  const std::string& name) {
  const double rad = asf.degrees ? core::kPi / 180.0 : 1.0;
  Skeleton& sk = asf.skeleton;
  sk.source = name;
  Joint root;
  root.name = "root";
  root.offset = asf.root_position;
  root.channels = asf.root_order;
  root.euler = EulerConvention::kAppliedInOrder;
  root.translation = TranslationMode::kAdd;
  root.axis = joint_axis(asf.root_orientation * rad, asf.root_axis, name, "root axis");
  sk.joints.push_back(root);
  std::map<std::string, std::size_t> bone_index;
  for (std::size_t b = 0; b < asf.bones.size(); ++b) bone_index[asf.bones[b].name] = b;
  std::vector<std::pair<std::string, int>> todo;  // (bone, parent joint), a stack
  auto push_children = [&](const std::string& parent, int parent_joint) {
    auto it = children.find(parent);
    if (it == children.end()) return;
    for (auto c = it->second.rbegin(); c != it->second.rend(); ++c) todo.emplace_back(*c, parent_joint);
  };
  push_children("root", 0);
  while (!todo.empty()) {
    auto [bname, pj] = todo.back();
    todo.pop_back();
    AsfBone& b = asf.bones[bone_index[bname]];
    b.parent = sk.joints[static_cast<std::size_t>(pj)].name;
    const Joint j = bone_joint(asf, b, bone_index, pj, rad, name);
    for (Channel c : b.dof)
      if (c == Channel::kLength) {
        core::Warning w;
        w.message = "bone '" + b.name + "' has an 'l' (stretch) dof: its values are read but not applied";
        w.where = at_line(name, -1, b.name);
        asf.warnings.push_back(w);
      }
    sk.joints.push_back(j);
    const int me = static_cast<int>(sk.joints.size()) - 1;
    b.joint = me;
    if (!children.count(b.name)) {
      Joint tip;
      tip.name = b.name + "_End";
      tip.parent = me;
      tip.end_site = true;
      tip.offset = b.direction * b.length;
      sk.joints.push_back(tip);
    } else {
      push_children(b.name, me);
    }
  }
  for (const auto& b : asf.bones)
    if (b.joint < 0) {
      core::Warning w;
      w.message = "bone '" + b.name + "' is not in the :hierarchy and is left out";
      w.where = at_line(name, -1, b.name);
      asf.warnings.push_back(w);
    }
  int col = 0;
  for (auto& j : sk.joints) {
    j.first_channel = col;
    col += static_cast<int>(j.channels.size());
  }
}

// Metres per file unit: given, from the CMU convention, or guessed from the
// rest figure's height.
void choose_units(Skeleton& sk, const Asf& asf, const AsfOptions& options) {
  if (options.metres_per_unit > 0) {
    sk.metres_per_unit = options.metres_per_unit;
    sk.units_note = "given";
  } else if (asf.length_unit != 1.0) {
    sk.metres_per_unit = 0.0254 / asf.length_unit;
    sk.units_note = "CMU convention: inches times the length unit " + detail::format_double(asf.length_unit);
  } else {
    const double e = sk.rest_extent();
    sk.metres_per_unit = e <= 5 ? 1.0 : e <= 100 ? 0.0254 : e <= 400 ? 0.01 : 0.001;
    char tall[64];
    std::snprintf(tall, sizeof tall, " (rest figure %.4g units tall)", e);
    sk.units_note =
        std::string(e <= 5 ? "metres" : e <= 100 ? "inches" : e <= 400 ? "centimetres" : "millimetres") + tall;
  }
}

}  // namespace

Asf parse_asf(const std::string& text, const std::string& name, const AsfOptions& options) {
  Asf asf;
  AsfSections sections(text, name, asf);
  sections.read();
  if (asf.root_order.empty())
    asf.root_order = {Channel::kXpos, Channel::kYpos, Channel::kZpos, Channel::kXrot, Channel::kYrot, Channel::kZrot};
  build_joints(asf, sections.children, name);
  asf.skeleton.up = core::Vec3::UnitY();
  choose_units(asf.skeleton, asf, options);
  asf.skeleton.validate();
  return asf;
}

Asf read_asf(const std::string& path, const AsfOptions& options) {
  return parse_asf(core::read_file(path), path, options);
}

namespace {

// The frames of an AMC file as they are read: one row of channel values per
// frame, the bones seen in the current frame and those the first frame had.
class AmcFrames {
 public:
  AmcFrames(const std::string& name, const Asf& asf, Clip& clip)
      : name_(name), asf_(asf), clip_(clip), sk_(clip.skeleton),
        row_(static_cast<std::size_t>(sk_.channel_count()), 0.0), seen_(sk_.joints.size(), 0),
        expected_(sk_.joints.size(), 0) {
    for (std::size_t j = 0; j < sk_.joints.size(); ++j)
      if (!sk_.joints[j].end_site) joint_of_[sk_.joints[j].name] = static_cast<int>(j);
  }

  long frames() const { return frames_; }
  // A frame-number line: the frame read so far (if any) is complete.
  void start_frame(double num, std::int64_t lineno, bool in_frames);
  // Appends the current frame; every bone of the first frame must be in it.
  void finish_frame(std::int64_t next_line);
  // "bone v1 v2 ...": the bone's values in the current frame.
  void read_bone_line(const std::vector<std::string_view>& tok, std::int64_t lineno);
  // Warns about bones without values, and moves the values into the clip.
  void finish_clip();

 private:
  const std::string& name_;
  const Asf& asf_;
  Clip& clip_;
  const Skeleton& sk_;
  std::map<std::string, int> joint_of_;
  std::vector<double> values_;
  std::vector<double> row_;
  std::vector<char> seen_, expected_;
  bool first_frame_ = true;
  long frame_number_ = 0, frames_ = 0;
  std::int64_t frame_line_ = 0;
};

void AmcFrames::start_frame(double num, std::int64_t lineno, bool in_frames) {
  if (in_frames) finish_frame(lineno);
  const auto next = core::to_integer<long>(num, core::ErrorKind::kCorrupt, at_line(name_, lineno), "frame number",
                                           -core::kMaxFrames, core::kMaxFrames);
  if (frames_ > 0 && next != frame_number_ + 1) {
    core::Warning w;
    w.message = "frame " + std::to_string(next) + " follows frame " + std::to_string(frame_number_);
    w.where = at_line(name_, lineno);
    clip_.warnings.push_back(w);
  }
  frame_number_ = next;
  frame_line_ = lineno;
}

void AmcFrames::finish_frame(std::int64_t next_line) {
  if (first_frame_) {
    expected_ = seen_;
    first_frame_ = false;
  } else {
    for (std::size_t j = 0; j < seen_.size(); ++j)
      if (expected_[j] && !seen_[j])
        throw core::Error(core::ErrorKind::kCorrupt,
                          "frame " + std::to_string(frame_number_) + " (from line " + std::to_string(frame_line_) +
                              ") has no line for bone '" + sk_.joints[j].name + "' (truncated file or a missing bone)",
                          at_line(name_, next_line, sk_.joints[j].name));
  }
  values_.insert(values_.end(), row_.begin(), row_.end());
  std::fill(seen_.begin(), seen_.end(), 0);
  ++frames_;
  core::check_frame_count(frames_, core::ErrorKind::kCorrupt, at_line(name_, next_line, "frames"));
}

void AmcFrames::read_bone_line(const std::vector<std::string_view>& tok, std::int64_t lineno) {
  const std::string bone(tok[0]);
  auto it = joint_of_.find(bone);
  if (it == joint_of_.end())
    throw core::Error(core::ErrorKind::kCorrupt, "unknown bone '" + bone + "' (not in the skeleton " + asf_.name + ")",
                      at_line(name_, lineno, bone));
  const Joint& j = sk_.joints[static_cast<std::size_t>(it->second)];
  if (tok.size() - 1 != j.channels.size())
    throw core::Error(core::ErrorKind::kCorrupt,
                      "bone '" + bone + "' has " + std::to_string(j.channels.size()) + " dof in the ASF, so " +
                          std::to_string(j.channels.size()) + " values were expected, got " +
                          std::to_string(tok.size() - 1),
                      at_line(name_, lineno, bone));
  if (seen_[static_cast<std::size_t>(it->second)])
    throw core::Error(core::ErrorKind::kCorrupt,
                      "bone '" + bone + "' appears twice in frame " + std::to_string(frame_number_),
                      at_line(name_, lineno, bone));
  seen_[static_cast<std::size_t>(it->second)] = 1;
  for (std::size_t k = 0; k + 1 < tok.size(); ++k) {
    double v = 0;
    if (!detail::parse_double(tok[k + 1], v) || !std::isfinite(v))
      throw core::Error(core::ErrorKind::kCorrupt, "expected a number, got '" + std::string(tok[k + 1]) + "'",
                        at_line(name_, lineno, bone));
    row_[static_cast<std::size_t>(j.first_channel) + k] = v;
  }
}

void AmcFrames::finish_clip() {
  for (std::size_t j = 0; j < sk_.joints.size(); ++j)
    if (!sk_.joints[j].channels.empty() && !expected_[j]) {
      core::Warning w;
      w.message = "bone '" + sk_.joints[j].name + "' has dof in the ASF but no values in the AMC: held at 0";
      w.where = at_line(name_, -1, sk_.joints[j].name);
      clip_.warnings.push_back(w);
    }
  const int nch = sk_.channel_count();
  clip_.values.resize(frames_, nch);
  if (nch > 0) std::copy(values_.begin(), values_.end(), clip_.values.data());
}

}  // namespace

Clip parse_amc(const std::string& text, const std::string& name, const Asf& asf, double fps) {
  {
    core::Location where;
    where.field = "fps";
    core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  }
  Clip clip;
  clip.skeleton = asf.skeleton;
  clip.skeleton.source = name;
  clip.frame_time = 1.0 / fps;
  bool degrees = asf.degrees;
  AmcFrames frames(name, asf, clip);
  const auto lines = detail::split_lines(text);
  std::vector<std::string_view> tok;
  bool in_frames = false;
  bool header_seen = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto lineno = static_cast<std::int64_t>(i + 1);
    detail::split_tokens(lines[i], tok);
    if (tok.empty()) continue;
    if (!in_frames) {
      if (tok[0].front() == '#') continue;
      if (tok[0].front() == ':') {
        header_seen = true;
        if (detail::iequals(tok[0], ":DEGREES")) degrees = true;
        else if (detail::iequals(tok[0], ":RADIANS")) degrees = false;
        continue;  // :FULLY-SPECIFIED and others
      }
    }
    double num = 0;
    if (tok.size() == 1 && detail::parse_double(tok[0], num) && num == std::floor(num)) {
      frames.start_frame(num, lineno, in_frames);
      in_frames = true;
      continue;
    }
    if (!in_frames) {
      if (!header_seen)
        throw core::Error(core::ErrorKind::kNotFormat,
                          "expected AMC header lines (':FULLY-SPECIFIED') or a frame number", at_line(name, lineno));
      throw core::Error(core::ErrorKind::kCorrupt, "expected a frame number, got '" + std::string(tok[0]) + "'",
                        at_line(name, lineno));
    }
    frames.read_bone_line(tok, lineno);
  }
  if (in_frames) frames.finish_frame(static_cast<std::int64_t>(lines.size()));
  if (frames.frames() == 0)
    throw core::Error(core::ErrorKind::kCorrupt, "the file has no frames",
                      at_line(name, static_cast<std::int64_t>(lines.size())));
  frames.finish_clip();
  clip.radians_per_unit = degrees ? core::kPi / 180.0 : 1.0;
  return clip;
}

Clip read_amc(const std::string& path, const Asf& asf, double fps) {
  return parse_amc(core::read_file(path), path, asf, fps);
}

}  // namespace midimotion::io
