#include "midimotion/io/skeleton.h"

#include <algorithm>
#include <cmath>

namespace midimotion::io {

const char* channel_name(Channel c) {
  switch (c) {
    case Channel::kXpos: return "Xposition";
    case Channel::kYpos: return "Yposition";
    case Channel::kZpos: return "Zposition";
    case Channel::kXrot: return "Xrotation";
    case Channel::kYrot: return "Yrotation";
    case Channel::kZrot: return "Zrotation";
    case Channel::kLength: return "l";
  }
  return "?";
}

int Skeleton::channel_count() const {
  int n = 0;
  for (const auto& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

int Skeleton::find(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> Skeleton::names() const {
  std::vector<std::string> out;
  out.reserve(joints.size());
  for (const auto& j : joints) out.push_back(j.name);
  return out;
}

core::RowMatrix Skeleton::rest_positions() const {
  core::RowMatrix out(static_cast<Eigen::Index>(joints.size()), 3);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    core::Vec3 p = joints[i].offset;
    if (joints[i].parent >= 0) p += out.row(joints[i].parent).transpose();
    out.row(static_cast<Eigen::Index>(i)) = p.transpose();
  }
  return out;
}

double Skeleton::rest_extent() const {
  if (joints.empty()) return 0.0;
  const core::RowMatrix p = rest_positions();
  return (p.colwise().maxCoeff() - p.colwise().minCoeff()).maxCoeff();
}

void Skeleton::validate() const {
  core::Location where;
  where.path = source;
  int next = 0;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = joints[i];
    where.field = j.name;
    if (j.parent >= static_cast<int>(i) || j.parent < -1)
      throw core::Error(core::ErrorKind::kInvalidData, "joint's parent must come before it", where);
    if (i > 0 && j.parent < 0)
      throw core::Error(core::ErrorKind::kInvalidData, "only the first joint may be a root", where);
    if (j.end_site && !j.channels.empty())
      throw core::Error(core::ErrorKind::kInvalidData, "an end site has no channels", where);
    if (!j.channels.empty()) {
      if (j.first_channel != next)
        throw core::Error(core::ErrorKind::kInvalidData, "channels are not laid out in joint order",
                          where);
      next += static_cast<int>(j.channels.size());
    }
    if (!j.offset.allFinite())
      throw core::Error(core::ErrorKind::kInvalidData, "offset is not finite", where);
  }
}

int Clip::column(const std::string& joint, Channel c) const {
  const int j = skeleton.find(joint);
  if (j < 0) return -1;
  const Joint& jt = skeleton.joints[static_cast<std::size_t>(j)];
  for (std::size_t k = 0; k < jt.channels.size(); ++k)
    if (jt.channels[k] == c) return jt.first_channel + static_cast<int>(k);
  return -1;
}

core::Mat3 Pose::rotation(Eigen::Index f, int j) const {
  const double* p = &rotations[(static_cast<std::size_t>(f) * joints + j) * 9];
  core::Mat3 m;
  m << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  return m;
}

core::Mat3 axis_rotation(int axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  core::Mat3 m;
  switch (axis) {
    case 0: m << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: m << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: m << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return m;
}

core::Mat3 channel_rotation(const Joint& joint, const double* values, double radians_per_unit) {
  core::Mat3 r = core::Mat3::Identity();
  const std::size_t n = joint.channels.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Channel c = joint.channels[k];
    if (c < Channel::kXrot || c > Channel::kZrot) continue;
    const core::Mat3 step =
        axis_rotation(static_cast<int>(c) - static_cast<int>(Channel::kXrot), values[k] * radians_per_unit);
    // BVH: the first channel is outermost; Acclaim: the first is applied first.
    r = joint.euler == EulerConvention::kChannelOrder ? core::Mat3(r * step) : core::Mat3(step * r);
  }
  return r;
}

Pose forward_kinematics(const Clip& clip, Eigen::Index frame_begin, Eigen::Index frame_end) {
  const Skeleton& sk = clip.skeleton;
  const Eigen::Index total = clip.frames();
  if (frame_end < 0 || frame_end > total) frame_end = total;
  if (frame_begin < 0) frame_begin = 0;
  if (frame_begin > frame_end) frame_begin = frame_end;
  if (clip.values.cols() != sk.channel_count()) {
    core::Location where;
    where.path = sk.source;
    throw core::Error(core::ErrorKind::kInvalidData,
                      "clip has " + std::to_string(clip.values.cols()) +
                          " channel columns but its skeleton " + std::to_string(sk.channel_count()),
                      where);
  }
  Pose pose;
  pose.frames = frame_end - frame_begin;
  pose.joints = static_cast<int>(sk.joints.size());
  const std::size_t nj = sk.joints.size();
  pose.positions.resize(static_cast<std::size_t>(pose.frames) * nj * 3);
  pose.rotations.resize(static_cast<std::size_t>(pose.frames) * nj * 9);
  // Axis inverses once per joint.
  std::vector<core::Mat3> axis_inv(nj);
  std::vector<bool> has_axis(nj);
  for (std::size_t j = 0; j < nj; ++j) {
    has_axis[j] = !sk.joints[j].axis.isIdentity(0.0);
    axis_inv[j] = sk.joints[j].axis.transpose();
  }
  std::vector<core::Mat3> world_r(nj);
  std::vector<core::Vec3> world_p(nj);
  for (Eigen::Index f = frame_begin; f < frame_end; ++f) {
    const double* row = clip.values.data() + f * clip.values.cols();
    for (std::size_t j = 0; j < nj; ++j) {
      const Joint& jt = sk.joints[j];
      core::Vec3 t = jt.offset;
      core::Mat3 r = core::Mat3::Identity();
      if (!jt.channels.empty()) {
        const double* v = row + jt.first_channel;
        for (std::size_t k = 0; k < jt.channels.size(); ++k) {
          const Channel c = jt.channels[k];
          if (c <= Channel::kZpos) {
            const int axis = static_cast<int>(c);
            t[axis] = jt.translation == TranslationMode::kReplace ? v[k] : t[axis] + v[k];
          }
        }
        r = channel_rotation(jt, v, clip.radians_per_unit);
        if (has_axis[j]) r = jt.axis * r * axis_inv[j];
      }
      if (jt.parent < 0) {
        world_r[j] = r;
        world_p[j] = t;
      } else {
        const auto pj = static_cast<std::size_t>(jt.parent);
        world_p[j] = world_p[pj] + world_r[pj] * t;
        world_r[j] = world_r[pj] * r;
      }
      const std::size_t base = static_cast<std::size_t>(f - frame_begin) * nj + j;
      double* p = &pose.positions[base * 3];
      p[0] = world_p[j][0];
      p[1] = world_p[j][1];
      p[2] = world_p[j][2];
      double* m = &pose.rotations[base * 9];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m[a * 3 + b] = world_r[j](a, b);
    }
  }
  return pose;
}

}  // namespace midimotion::io
