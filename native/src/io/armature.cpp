#include "midimotion/io/armature.h"

#include <Eigen/Geometry>
#include <cmath>

namespace midimotion::io {

namespace {

// Blender's roll-0 bone orientation for a unit direction y: the smallest
// rotation taking +Y onto y (columns are the bone's X, Y, Z axes).
core::Mat3 bone_basis(const core::Vec3& y) {
  const core::Vec3 up = core::Vec3::UnitY();
  const double c = up.dot(y);
  if (c < -1.0 + 1e-9) {
    core::Mat3 m;
    m << -1, 0, 0, 0, -1, 0, 0, 0, 1;
    return m;
  }
  const core::Vec3 v = up.cross(y);
  core::Mat3 vx;
  vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return core::Mat3::Identity() + vx + vx * vx / (1.0 + c);
}

}  // namespace

ArmatureRest armature_rest(const Skeleton& sk, double scale, bool z_up) {
  ArmatureRest out;
  out.scale = scale > 0 ? scale : sk.metres_per_unit;
  if (z_up) out.axes << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const core::RowMatrix rest = sk.rest_positions();
  const double extent = std::max(sk.rest_extent(), 1e-9);
  const std::size_t nj = sk.joints.size();
  std::vector<int> bone_of(nj, -1);
  for (std::size_t j = 0; j < nj; ++j) {
    if (sk.joints[j].end_site) continue;
    bone_of[j] = static_cast<int>(out.names.size());
    out.names.push_back(sk.joints[j].name);
    out.joints.push_back(static_cast<int>(j));
    const int p = sk.joints[j].parent;
    out.parents.push_back(p >= 0 ? bone_of[static_cast<std::size_t>(p)] : -1);
  }
  const auto nb = static_cast<Eigen::Index>(out.names.size());
  out.heads.resize(nb, 3);
  out.tails.resize(nb, 3);
  out.matrices.resize(static_cast<std::size_t>(nb));
  std::vector<core::Vec3> sum(nj, core::Vec3::Zero());
  std::vector<int> count(nj, 0);
  for (std::size_t j = 0; j < nj; ++j) {
    const int p = sk.joints[j].parent;
    if (p < 0) continue;
    sum[static_cast<std::size_t>(p)] += sk.joints[j].offset;
    ++count[static_cast<std::size_t>(p)];
  }
  std::vector<core::Vec3> dir_file(static_cast<std::size_t>(nb));
  for (Eigen::Index b = 0; b < nb; ++b) {
    const auto j = static_cast<std::size_t>(out.joints[static_cast<std::size_t>(b)]);
    core::Vec3 d = count[j] ? core::Vec3(sum[j] / count[j]) : core::Vec3::Zero();
    if (d.norm() < 0.01 * extent) {
      const int pb = out.parents[static_cast<std::size_t>(b)];
      const core::Vec3 along = pb >= 0 ? dir_file[static_cast<std::size_t>(pb)] : sk.up.normalized();
      d = along * 0.05 * extent;
    }
    dir_file[static_cast<std::size_t>(b)] = d.normalized();
    const core::Vec3 head = out.scale * (out.axes * rest.row(static_cast<Eigen::Index>(j)).transpose());
    const core::Vec3 tail = head + out.scale * (out.axes * d);
    out.heads.row(b) = head.transpose();
    out.tails.row(b) = tail.transpose();
    core::Mat4 m = core::Mat4::Identity();
    m.block<3, 3>(0, 0) = bone_basis((tail - head).normalized());
    m.block<3, 1>(0, 3) = head;
    out.matrices[static_cast<std::size_t>(b)] = m;
  }
  return out;
}

PoseTracks pose_tracks(const Clip& clip, const ArmatureRest& rest) {
  const Skeleton& sk = clip.skeleton;
  for (std::size_t b = 0; b < rest.joints.size(); ++b) {
    const int j = rest.joints[b];
    if (j < 0 || j >= static_cast<int>(sk.joints.size()) || sk.joints[static_cast<std::size_t>(j)].name != rest.names[b]) {
      core::Location where;
      where.field = "rest";
      throw core::Error(core::ErrorKind::kInvalidArgument, "the rest armature was not made from this clip's skeleton",
                        where);
    }
  }
  const Pose pose = forward_kinematics(clip);
  PoseTracks out;
  out.frames = pose.frames;
  out.bones = static_cast<int>(rest.names.size());
  const std::size_t nb = rest.names.size();
  out.quaternions.resize(static_cast<std::size_t>(out.frames) * nb * 4);
  out.locations.resize(static_cast<std::size_t>(out.frames) * nb * 3);
  const core::RowMatrix restp = sk.rest_positions();
  const core::Mat3& a = rest.axes;
  std::vector<core::Mat4> rinv(nb);
  std::vector<core::Vec3> rest_arm(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    rinv[b] = rest.matrices[b].inverse();
    rest_arm[b] = rest.scale * (a * restp.row(rest.joints[b]).transpose());
  }
  std::vector<core::Mat4> d(nb);
  std::vector<Eigen::Quaterniond> prev(nb, Eigen::Quaterniond::Identity());
  for (Eigen::Index f = 0; f < pose.frames; ++f) {
    for (std::size_t b = 0; b < nb; ++b) {
      const int j = rest.joints[b];
      // D = G(f) * G(rest)^-1 in armature space; G(rest) has no rotation.
      const core::Mat3 w = a * pose.rotation(f, j) * a.transpose();
      const core::Vec3 p = rest.scale * (a * pose.position(f, j));
      core::Mat4 db = core::Mat4::Identity();
      db.block<3, 3>(0, 0) = w;
      db.block<3, 1>(0, 3) = p - w * rest_arm[b];
      d[b] = db;
      const int pb = rest.parents[b];
      const core::Mat4 e = pb >= 0 ? core::Mat4(d[static_cast<std::size_t>(pb)].inverse() * db) : db;
      const core::Mat4 l = rinv[b] * e * rest.matrices[b];
      Eigen::Quaterniond q(core::Mat3(l.block<3, 3>(0, 0)));
      q.normalize();
      if (f > 0 && q.dot(prev[b]) < 0) q.coeffs() *= -1.0;
      prev[b] = q;
      double* qo = &out.quaternions[(static_cast<std::size_t>(f) * nb + b) * 4];
      qo[0] = q.w();
      qo[1] = q.x();
      qo[2] = q.y();
      qo[3] = q.z();
      double* lo = &out.locations[(static_cast<std::size_t>(f) * nb + b) * 3];
      lo[0] = l(0, 3);
      lo[1] = l(1, 3);
      lo[2] = l(2, 3);
    }
  }
  return out;
}

}  // namespace midimotion::io
