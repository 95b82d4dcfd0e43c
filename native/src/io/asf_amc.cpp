#include "midimotion/io/asf_amc.h"

#include <cmath>
#include <map>
#include <set>

#include "midimotion/core/limits.h"
#include "mocap_text.h"

namespace midimotion::io {

namespace {

using detail::at_line;

constexpr double kPi = 3.14159265358979323846;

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

Asf parse_asf(const std::string& text, const std::string& name, const AsfOptions& options) {
  const std::vector<Tok> toks = tokenize(text);
  Asf asf;
  std::size_t i = 0;
  const std::size_t n = toks.size();
  auto line_of = [&](std::size_t k) { return k < n ? toks[k].line : (n ? toks[n - 1].line : 1); };
  auto fail = [&](std::size_t k, const std::string& msg, const std::string& field = {}) -> void {
    throw core::Error(core::ErrorKind::kCorrupt, msg, at_line(name, line_of(k), field));
  };
  auto number = [&](std::size_t k, const char* field) {
    double v = 0;
    if (k >= n || !detail::parse_double(toks[k].text, v))
      fail(k, "expected a number, got '" + std::string(k < n ? toks[k].text : "end of file") + "'", field);
    return v;
  };
  bool any_section = false;
  std::map<std::string, std::vector<std::string>> children;
  std::vector<std::string> hierarchy_order;
  std::map<std::string, std::int64_t> hierarchy_line;
  while (i < n) {
    const std::string_view t = toks[i].text;
    if (!is_section(t)) {
      if (!any_section) throw core::Error(core::ErrorKind::kNotFormat, "expected ':version' or another ':' keyword of an ASF file",
                                          at_line(name, toks[i].line));
      ++i;  // stray data of an ignored section
      continue;
    }
    any_section = true;
    const std::string key = detail::lower(t);
    const std::int64_t key_line = toks[i].line;
    ++i;
    auto rest_of_line = [&]() {
      std::string s;
      while (i < n && toks[i].line == key_line) {
        s += (s.empty() ? "" : " ") + std::string(toks[i].text);
        ++i;
      }
      return s;
    };
    if (key == ":version") {
      asf.version = rest_of_line();
    } else if (key == ":name") {
      asf.name = rest_of_line();
    } else if (key == ":units") {
      while (i < n && !is_section(toks[i].text)) {
        const std::string u = detail::lower(toks[i].text);
        if (i + 1 >= n) fail(i, "expected a value after '" + u + "'", u);
        if (u == "mass") asf.mass_unit = number(i + 1, "mass");
        else if (u == "length") asf.length_unit = number(i + 1, "length");
        else if (u == "angle") {
          const std::string a = detail::lower(toks[i + 1].text);
          if (a == "deg" || a == "degrees" || a == "degree") asf.degrees = true;
          else if (a == "rad" || a == "radians" || a == "radian") asf.degrees = false;
          else fail(i + 1, "expected 'deg' or 'rad', got '" + a + "'", "angle");
        }
        i += 2;
      }
      if (!(asf.length_unit > 0) || !std::isfinite(asf.length_unit))
        throw core::Error(core::ErrorKind::kCorrupt, "expected a length unit > 0", at_line(name, key_line, "length"));
    } else if (key == ":documentation") {
      // Read until the next line that starts with a keyword.
      const auto lines = detail::split_lines(text);
      std::string doc;
      while (i < n && !is_section(toks[i].text)) ++i;
      const std::int64_t end_line = i < n ? toks[i].line : static_cast<std::int64_t>(lines.size()) + 1;
      for (std::int64_t l = key_line; l + 1 < end_line && l < static_cast<std::int64_t>(lines.size()); ++l)
        doc += std::string(detail::trim(lines[static_cast<std::size_t>(l)])) + "\n";
      asf.documentation = doc;
    } else if (key == ":root") {
      while (i < n && !is_section(toks[i].text)) {
        const std::string k = detail::lower(toks[i].text);
        const std::int64_t l = toks[i].line;
        ++i;
        if (k == "order") {
          asf.root_order.clear();
          while (i < n && toks[i].line == l) {
            Channel c;
            if (!dof_from(toks[i].text, c) || c == Channel::kLength)
              fail(i, "expected TX TY TZ RX RY RZ tokens, got '" + std::string(toks[i].text) + "'", "order");
            asf.root_order.push_back(c);
            ++i;
          }
        } else if (k == "axis") {
          if (i >= n) fail(i, "expected a rotation order", "axis");
          asf.root_axis = std::string(toks[i].text);
          ++i;
        } else if (k == "position" || k == "orientation") {
          core::Vec3 v(number(i, k.c_str()), number(i + 1, k.c_str()), number(i + 2, k.c_str()));
          i += 3;
          (k == "position" ? asf.root_position : asf.root_orientation) = v;
        } else {
          while (i < n && toks[i].line == l) ++i;  // unknown: ignore the line
        }
      }
    } else if (key == ":bonedata") {
      while (i < n && !is_section(toks[i].text)) {
        if (!detail::iequals(toks[i].text, "begin")) fail(i, "expected 'begin' of a bone, got '" + std::string(toks[i].text) + "'");
        const std::size_t begin = i;
        ++i;
        AsfBone b;
        bool has_dir = false, has_len = false;
        while (true) {
          if (i >= n || is_section(toks[i].text)) fail(begin, "a bone's 'begin' has no 'end'");
          const std::string k = detail::lower(toks[i].text);
          const std::int64_t l = toks[i].line;
          ++i;
          if (k == "end") break;
          if (k == "id") {
            b.id = core::to_integer<int>(number(i, "id"), core::ErrorKind::kCorrupt, at_line(name, line_of(i), "id"),
                                         "bone id");
            ++i;
          } else if (k == "name") {
            if (i >= n) fail(i, "expected a bone name", "name");
            b.name = std::string(toks[i].text);
            ++i;
          } else if (k == "direction") {
            b.direction = core::Vec3(number(i, "direction"), number(i + 1, "direction"), number(i + 2, "direction"));
            i += 3;
            has_dir = true;
          } else if (k == "length") {
            b.length = number(i, "length");
            ++i;
            has_len = true;
          } else if (k == "axis") {
            b.axis_angles = core::Vec3(number(i, "axis"), number(i + 1, "axis"), number(i + 2, "axis"));
            i += 3;
            if (i >= n || toks[i].line != toks[i - 1].line) fail(i - 1, "expected the axis rotation order after the 3 angles", "axis");
            b.axis_order = std::string(toks[i].text);
            ++i;
          } else if (k == "dof") {
            b.dof.clear();
            while (i < n && toks[i].line == l) {
              Channel c;
              if (!dof_from(toks[i].text, c))
                fail(i, "expected dof tokens (tx ty tz rx ry rz l), got '" + std::string(toks[i].text) + "'", "dof");
              b.dof.push_back(c);
              ++i;
            }
          } else if (k == "limits") {
            b.limits.clear();
            for (std::size_t d = 0; d < b.dof.size(); ++d) {
              const double lo = number(i, "limits"), hi = number(i + 1, "limits");
              b.limits.emplace_back(lo, hi);
              i += 2;
            }
          } else {
            while (i < n && toks[i].line == l) ++i;  // bodymass, cofmass, vendor keywords
          }
        }
        if (b.name.empty()) fail(begin, "a bone without a name", "name");
        if (!has_dir || !has_len) fail(begin, "bone '" + b.name + "' needs a direction and a length", b.name);
        if (asf.bone(b.name)) fail(begin, "a second bone named '" + b.name + "'", b.name);
        if (b.name == "root") fail(begin, "a bone may not be named 'root'", b.name);
        const double dn = b.direction.norm();
        if (dn > 0) b.direction /= dn;
        asf.bones.push_back(std::move(b));
      }
    } else if (key == ":hierarchy") {
      if (i >= n || !detail::iequals(toks[i].text, "begin")) fail(i, "expected 'begin' after ':hierarchy'");
      ++i;
      while (true) {
        if (i >= n || is_section(toks[i].text)) fail(i, "the hierarchy has no 'end'");
        if (detail::iequals(toks[i].text, "end")) {
          ++i;
          break;
        }
        const std::int64_t l = toks[i].line;
        const std::string parent(toks[i].text);
        ++i;
        if (parent != "root" && !hierarchy_line.count(parent))
          throw core::Error(core::ErrorKind::kCorrupt,
                            "parent '" + parent + "' was not named as a child on an earlier line (or is not 'root')",
                            at_line(name, l, parent));
        while (i < n && toks[i].line == l) {
          const std::string child(toks[i].text);
          if (!asf.bone(child))
            throw core::Error(core::ErrorKind::kCorrupt, "unknown bone '" + child + "' (not in :bonedata)",
                              at_line(name, l, child));
          if (hierarchy_line.count(child))
            throw core::Error(core::ErrorKind::kCorrupt, "bone '" + child + "' has two parents",
                              at_line(name, l, child));
          hierarchy_line[child] = l;
          children[parent].push_back(child);
          ++i;
        }
      }
    } else {
      // :skin and vendor sections: skip their data.
      while (i < n && !is_section(toks[i].text)) ++i;
    }
  }
  if (!any_section) throw core::Error(core::ErrorKind::kNotFormat, "the file is empty", at_line(name, 1));
  if (asf.root_order.empty())
    asf.root_order = {Channel::kXpos, Channel::kYpos, Channel::kZpos, Channel::kXrot, Channel::kYrot, Channel::kZrot};
  const double rad = asf.degrees ? kPi / 180.0 : 1.0;

  // Build the joints parent-first (depth first in hierarchy order).
  Skeleton& sk = asf.skeleton;
  sk.source = name;
  Joint root;
  root.name = "root";
  root.offset = asf.root_position;
  root.channels = asf.root_order;
  root.euler = EulerConvention::kAppliedInOrder;
  root.translation = TranslationMode::kAdd;
  try {
    root.axis = acclaim_rotation(asf.root_orientation * rad, asf.root_axis);
  } catch (const core::Error& e) {
    throw core::Error(core::ErrorKind::kCorrupt, e.message(), at_line(name, -1, "root axis"));
  }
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
    Joint j;
    j.name = b.name;
    j.parent = pj;
    if (pj > 0) {
      const AsfBone& p = asf.bones[bone_index[b.parent]];
      j.offset = p.direction * p.length;
    }
    j.channels = b.dof;
    j.euler = EulerConvention::kAppliedInOrder;
    j.translation = TranslationMode::kAdd;
    try {
      j.axis = acclaim_rotation(b.axis_angles * rad, b.axis_order);
    } catch (const core::Error& e) {
      throw core::Error(core::ErrorKind::kCorrupt, e.message(), at_line(name, -1, b.name));
    }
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
  sk.up = core::Vec3::UnitY();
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
  sk.validate();
  return asf;
}

Asf read_asf(const std::string& path, const AsfOptions& options) {
  return parse_asf(detail::read_text_file(path), path, options);
}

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
  const Skeleton& sk = clip.skeleton;
  const int nch = sk.channel_count();
  std::map<std::string, int> joint_of;
  for (std::size_t j = 0; j < sk.joints.size(); ++j)
    if (!sk.joints[j].end_site) joint_of[sk.joints[j].name] = static_cast<int>(j);
  const auto lines = detail::split_lines(text);
  std::vector<std::string_view> tok;
  std::vector<double> values;
  std::vector<double> row(static_cast<std::size_t>(nch), 0.0);
  std::vector<char> seen(sk.joints.size(), 0), expected(sk.joints.size(), 0);
  bool in_frames = false, first_frame = true;
  long frame_number = 0, frames = 0;
  std::int64_t frame_line = 0;
  bool header_seen = false;
  auto finish_frame = [&](std::int64_t next_line) {
    if (first_frame) {
      expected = seen;
      first_frame = false;
    } else {
      for (std::size_t j = 0; j < seen.size(); ++j)
        if (expected[j] && !seen[j])
          throw core::Error(core::ErrorKind::kCorrupt,
                            "frame " + std::to_string(frame_number) + " (from line " + std::to_string(frame_line) +
                                ") has no line for bone '" + sk.joints[j].name +
                                "' (truncated file or a missing bone)",
                            at_line(name, next_line, sk.joints[j].name));
    }
    values.insert(values.end(), row.begin(), row.end());
    std::fill(seen.begin(), seen.end(), 0);
    ++frames;
    core::check_frame_count(frames, core::ErrorKind::kCorrupt, at_line(name, next_line, "frames"));
  };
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
      if (in_frames) finish_frame(lineno);
      in_frames = true;
      const auto next = core::to_integer<long>(num, core::ErrorKind::kCorrupt, at_line(name, lineno), "frame number",
                                               -core::kMaxFrames, core::kMaxFrames);
      if (frames > 0 && next != frame_number + 1) {
        core::Warning w;
        w.message = "frame " + std::to_string(next) + " follows frame " + std::to_string(frame_number);
        w.where = at_line(name, lineno);
        clip.warnings.push_back(w);
      }
      frame_number = next;
      frame_line = lineno;
      continue;
    }
    if (!in_frames) {
      if (!header_seen)
        throw core::Error(core::ErrorKind::kNotFormat, "expected AMC header lines (':FULLY-SPECIFIED') or a frame number",
                          at_line(name, lineno));
      throw core::Error(core::ErrorKind::kCorrupt, "expected a frame number, got '" + std::string(tok[0]) + "'",
                        at_line(name, lineno));
    }
    const std::string bone(tok[0]);
    auto it = joint_of.find(bone);
    if (it == joint_of.end())
      throw core::Error(core::ErrorKind::kCorrupt, "unknown bone '" + bone + "' (not in the skeleton " + asf.name + ")",
                        at_line(name, lineno, bone));
    const Joint& j = sk.joints[static_cast<std::size_t>(it->second)];
    if (tok.size() - 1 != j.channels.size())
      throw core::Error(core::ErrorKind::kCorrupt,
                        "bone '" + bone + "' has " + std::to_string(j.channels.size()) + " dof in the ASF, so " +
                            std::to_string(j.channels.size()) + " values were expected, got " +
                            std::to_string(tok.size() - 1),
                        at_line(name, lineno, bone));
    if (seen[static_cast<std::size_t>(it->second)])
      throw core::Error(core::ErrorKind::kCorrupt, "bone '" + bone + "' appears twice in frame " + std::to_string(frame_number),
                        at_line(name, lineno, bone));
    seen[static_cast<std::size_t>(it->second)] = 1;
    for (std::size_t k = 0; k + 1 < tok.size(); ++k) {
      double v = 0;
      if (!detail::parse_double(tok[k + 1], v) || !std::isfinite(v))
        throw core::Error(core::ErrorKind::kCorrupt, "expected a number, got '" + std::string(tok[k + 1]) + "'",
                          at_line(name, lineno, bone));
      row[static_cast<std::size_t>(j.first_channel) + k] = v;
    }
  }
  if (in_frames) finish_frame(static_cast<std::int64_t>(lines.size()));
  if (frames == 0)
    throw core::Error(core::ErrorKind::kCorrupt, "the file has no frames", at_line(name, static_cast<std::int64_t>(lines.size())));
  for (std::size_t j = 0; j < sk.joints.size(); ++j)
    if (!sk.joints[j].channels.empty() && !expected[j]) {
      core::Warning w;
      w.message = "bone '" + sk.joints[j].name + "' has dof in the ASF but no values in the AMC: held at 0";
      w.where = at_line(name, -1, sk.joints[j].name);
      clip.warnings.push_back(w);
    }
  clip.values.resize(frames, nch);
  if (nch > 0) std::copy(values.begin(), values.end(), clip.values.data());
  clip.radians_per_unit = degrees ? kPi / 180.0 : 1.0;
  return clip;
}

Clip read_amc(const std::string& path, const Asf& asf, double fps) {
  return parse_amc(detail::read_text_file(path), path, asf, fps);
}

}  // namespace midimotion::io
