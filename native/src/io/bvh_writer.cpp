#include "midimotion/io/bvh_writer.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "midimotion/core/error.h"
#include "midimotion/core/file_io.h"
#include "midimotion/core/math.h"

namespace midimotion::io {

namespace {

void number(std::string& out, double v) {
  char buf[32];
  if (std::abs(v) < 5e-13) v = 0.0;  // no "-0" or 1e-17 noise in the file
  std::snprintf(buf, sizeof buf, "%.9g", v);
  out += buf;
}

bool is_rotation(Channel c) { return c == Channel::kXrot || c == Channel::kYrot || c == Channel::kZrot; }

// Checks that BVH can express the clip; returns each joint's children.
std::vector<std::vector<int>> check_clip(const Clip& clip) {
  const Skeleton& s = clip.skeleton;
  if (s.joints.empty()) core::throw_invalid_argument("skeleton", "has no joints");
  if (!(clip.frame_time > 0.0) || !std::isfinite(clip.frame_time))
    core::throw_invalid_argument("frame_time", "must be > 0");
  const int channels = s.channel_count();
  if (clip.values.cols() != channels && clip.values.rows() > 0)
    core::throw_invalid_argument("values", "must have one column per channel (" + std::to_string(channels) + ")");
  std::vector<std::vector<int>> children(s.joints.size());
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    const Joint& jt = s.joints[j];
    if (jt.parent >= static_cast<int>(j)) core::throw_invalid_argument(jt.name, "joints must be parent-first");
    if (j > 0 && jt.parent < 0) core::throw_invalid_argument(jt.name, "a BVH file has a single root");
    if (j == 0 && jt.parent >= 0) core::throw_invalid_argument(jt.name, "the first joint must be the root");
    if (!jt.axis.isIdentity(1e-12)) core::throw_invalid_argument(jt.name, "BVH joints have no axis rotation");
    if (jt.euler != EulerConvention::kChannelOrder || jt.translation != TranslationMode::kReplace)
      core::throw_invalid_argument(jt.name, "uses ASF conventions that BVH cannot express");
    if (jt.end_site && !jt.channels.empty()) core::throw_invalid_argument(jt.name, "an end site has no channels");
    if (jt.name.empty() || jt.name.find_first_of(" \t\r\n{}") != std::string::npos)
      core::throw_invalid_argument("joint " + std::to_string(j), "a BVH joint name must be one word");
    for (Channel c : jt.channels)
      if (c == Channel::kLength) core::throw_invalid_argument(jt.name, "BVH has no length channel");
    if (jt.parent >= 0) children[static_cast<std::size_t>(jt.parent)].push_back(static_cast<int>(j));
  }
  return children;
}

// The HIERARCHY section: depth-first, in the skeleton's order (children of a
// joint by index).
void write_hierarchy(std::string& out, const Skeleton& s, const std::vector<std::vector<int>>& children) {
  out += "HIERARCHY\n";
  struct Item {
    int joint;
    int depth;
    bool close;
  };
  std::vector<Item> stack{{0, 0, false}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const std::string pad(static_cast<std::size_t>(it.depth) * 2, ' ');
    if (it.close) {
      out += pad + "}\n";
      continue;
    }
    const Joint& jt = s.joints[static_cast<std::size_t>(it.joint)];
    if (jt.end_site) out += pad + "End Site\n";
    else out += pad + (it.joint == 0 ? "ROOT " : "JOINT ") + jt.name + "\n";
    out += pad + "{\n" + pad + "  OFFSET ";
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      number(out, jt.offset[k]);
    }
    out += "\n";
    if (!jt.end_site) {
      out += pad + "  CHANNELS " + std::to_string(jt.channels.size());
      for (Channel c : jt.channels) out += std::string(" ") + channel_name(c);
      out += "\n";
      if (children[static_cast<std::size_t>(it.joint)].empty())
        core::throw_invalid_argument(jt.name, "a joint without children needs an end site");
    }
    stack.push_back({it.joint, it.depth, true});
    const auto& ch = children[static_cast<std::size_t>(it.joint)];
    for (auto c = ch.rbegin(); c != ch.rend(); ++c) stack.push_back({*c, it.depth + 1, false});
  }
}

// The MOTION section: rotations in degrees, one line per frame.
void write_motion(std::string& out, const Clip& clip) {
  const Skeleton& s = clip.skeleton;
  const int channels = s.channel_count();
  // Each column's unit factor.
  std::vector<double> factor(static_cast<std::size_t>(channels), 1.0);
  for (const Joint& jt : s.joints)
    for (std::size_t k = 0; k < jt.channels.size(); ++k)
      if (is_rotation(jt.channels[k]))
        factor[static_cast<std::size_t>(jt.first_channel) + k] = clip.radians_per_unit * 180.0 / core::kPi;

  out += "MOTION\nFrames: " + std::to_string(clip.values.rows()) + "\nFrame Time: ";
  number(out, clip.frame_time);
  out += "\n";
  for (Eigen::Index f = 0; f < clip.values.rows(); ++f) {
    for (int c = 0; c < channels; ++c) {
      if (c) out += ' ';
      const double v = clip.values(f, c) * factor[static_cast<std::size_t>(c)];
      if (!std::isfinite(v)) core::throw_invalid_argument("values", "frame " + std::to_string(f) + " is not finite");
      number(out, v);
    }
    out += "\n";
  }
}

}  // namespace

std::string format_bvh(const Clip& clip) {
  const std::vector<std::vector<int>> children = check_clip(clip);
  std::string out;
  write_hierarchy(out, clip.skeleton, children);
  write_motion(out, clip);
  return out;
}

void write_bvh(const Clip& clip, const std::string& path) {
  core::write_file_atomically(path, format_bvh(clip));
}

}  // namespace midimotion::io
