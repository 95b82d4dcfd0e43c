#include "midimotion/io/take_extract.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>

#include "midimotion/core/limits.h"
#include "mocap_text.h"

namespace midimotion::io {

namespace {

struct Convention {
  const char* name;
  const char* left;   // side token substituted for "{}" in the patterns
  const char* right;
  std::vector<const char*> upper, fore, hand;
  std::vector<const char*> chest;
};

const std::vector<Convention>& conventions() {
  static const std::vector<Convention> table = {
      {"cmu_asf", "l", "r", {"{}humerus"}, {"{}radius"}, {"{}wrist"},
       {"thorax", "upperback", "lowerback", "root"}},
      {"cmu_bvh_daz", "l", "r", {"{}Shldr"}, {"{}ForeArm"}, {"{}Hand"}, {"chest", "abdomen", "hip"}},
      {"cmu_bvh_max", "Left", "Right", {"{}Shoulder"}, {"{}Elbow"}, {"{}Wrist"},
       {"Chest2", "Chest", "Spine1", "Spine", "lowerback", "Hips"}},
      {"mixamo", "Left", "Right", {"{}Arm"}, {"{}ForeArm"}, {"{}Hand"},
       {"Spine2", "Spine1", "Spine", "Hips"}},
      {"biovision", "Left", "Right", {"{}UpArm"}, {"{}LowArm"}, {"{}Hand"}, {"Chest", "Chest2", "Hips"}},
      {"rigify", ".L", ".R", {"ORG-upper_arm{}", "upper_arm{}", "DEF-upper_arm{}"},
       {"ORG-forearm{}", "forearm{}", "DEF-forearm{}"}, {"ORG-hand{}", "hand{}", "DEF-hand{}"},
       {"ORG-spine.003", "spine.003", "DEF-spine.003", "ORG-spine.002", "spine.002", "DEF-spine.002",
        "torso"}},
      {"auto_rig_pro", ".l", ".r", {"arm_stretch{}", "c_arm_fk{}"}, {"forearm_stretch{}", "c_forearm_fk{}"},
       {"hand{}", "c_hand_fk{}"},
       {"spine_03.x", "spine_02.x", "c_spine_03.x", "c_spine_02.x", "spine_01.x", "c_root_master.x",
        "root.x"}},
      {"makehuman", ".L", ".R", {"upperarm01{}"}, {"lowerarm01{}"}, {"wrist{}"},
       {"spine01", "spine02", "spine03", "spine04", "spine05"}},
      {"makehuman_game", "_l", "_r", {"upperarm{}"}, {"lowerarm{}"}, {"hand{}"},
       {"spine_03", "spine_02", "spine_01", "pelvis"}},
      {"vrm", "left", "right", {"{}UpperArm"}, {"{}LowerArm"}, {"{}Hand"},
       {"upperChest", "chest", "spine", "hips"}},
      {"vroid", "L", "R", {"J_Bip_{}_UpperArm"}, {"J_Bip_{}_LowerArm"}, {"J_Bip_{}_Hand"},
       {"J_Bip_C_UpperChest", "J_Bip_C_Chest", "J_Bip_C_Spine", "J_Bip_C_Hips"}},
  };
  return table;
}

std::string key_of(const std::string& name) {
  const std::size_t colon = name.rfind(':');
  return detail::lower(colon == std::string::npos ? name : name.substr(colon + 1));
}

std::string substitute(const char* pattern, const char* side) {
  std::string p(pattern);
  const std::size_t at = p.find("{}");
  if (at != std::string::npos) p.replace(at, 2, side);
  return p;
}

std::string list_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

core::Mat3 orthonormal(const core::Mat3& m) {
  Eigen::JacobiSVD<core::Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  core::Mat3 r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    core::Mat3 u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

[[noreturn]] void fail(core::ErrorKind kind, const std::string& field, const std::string& message,
                       const std::string& path = {}) {
  core::Location where;
  where.field = field;
  where.path = path;
  throw core::Error(kind, message, where);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

}  // namespace

std::vector<std::string> arm_conventions() {
  std::vector<std::string> out;
  for (const auto& c : conventions()) out.push_back(c.name);
  return out;
}

ArmJoints detect_arm_joints(const std::vector<std::string>& names) {
  std::map<std::string, std::string> by_key;
  bool mixamo_prefix = false;
  for (const auto& n : names) {
    by_key.emplace(key_of(n), n);
    if (detail::lower(n).rfind("mixamorig", 0) == 0) mixamo_prefix = true;
  }
  auto find_any = [&](const std::vector<const char*>& patterns, const char* side, std::string& out) {
    for (const char* p : patterns) {
      auto it = by_key.find(detail::lower(substitute(p, side)));
      if (it != by_key.end()) {
        out = it->second;
        return true;
      }
    }
    return false;
  };
  for (const auto& c : conventions()) {
    ArmJoints j;
    if (!find_any(c.upper, c.left, j.left_upper_arm) || !find_any(c.fore, c.left, j.left_forearm) ||
        !find_any(c.hand, c.left, j.left_hand) || !find_any(c.upper, c.right, j.right_upper_arm) ||
        !find_any(c.fore, c.right, j.right_forearm) || !find_any(c.hand, c.right, j.right_hand))
      continue;
    if (!find_any(c.chest, "", j.chest)) {
      // No chest of this convention: the first joint (the root, in file or
      // hierarchy order) orients the body frame instead.
      j.chest = names.front();
    }
    j.convention = c.name;
    if (j.convention == std::string("mixamo") && !mixamo_prefix) j.convention = "motionbuilder";
    return j;
  }
  fail(core::ErrorKind::kInvalidData, "joints",
       "cannot tell which joints are the arms (known conventions: cmu_asf, cmu_bvh_daz, cmu_bvh_max, "
       "mixamo/motionbuilder, biovision, rigify, auto_rig_pro, makehuman, makehuman_game, vrm, vroid); "
       "name them explicitly. Joints found: " + list_names(names));
}

ArmJoints resolve_arm_joints(const std::vector<std::string>& names, const ArmJoints& given) {
  std::string* gf[7];
  const std::string* fields[7] = {&given.left_upper_arm, &given.left_forearm, &given.left_hand,
                                  &given.right_upper_arm, &given.right_forearm, &given.right_hand,
                                  &given.chest};
  static const char* field_names[7] = {"left_upper_arm", "left_forearm", "left_hand", "right_upper_arm",
                                       "right_forearm", "right_hand", "chest"};
  bool all = true;
  for (int k = 0; k < 7; ++k) {
    if (fields[k]->empty()) {
      all = false;
      continue;
    }
    if (std::find(names.begin(), names.end(), *fields[k]) == names.end())
      fail(core::ErrorKind::kInvalidData, field_names[k],
           "no joint named '" + *fields[k] + "'. Joints found: " + list_names(names));
  }
  ArmJoints out;
  if (all) {
    out = given;
    if (out.convention.empty()) out.convention = "custom";
    return out;
  }
  out = detect_arm_joints(names);
  gf[0] = &out.left_upper_arm;
  gf[1] = &out.left_forearm;
  gf[2] = &out.left_hand;
  gf[3] = &out.right_upper_arm;
  gf[4] = &out.right_forearm;
  gf[5] = &out.right_hand;
  gf[6] = &out.chest;
  bool changed = false;
  for (int k = 0; k < 7; ++k)
    if (!fields[k]->empty() && *fields[k] != *gf[k]) {
      *gf[k] = *fields[k];
      changed = true;
    }
  if (changed) out.convention += "+custom";
  return out;
}

core::Positions resample_linear(const core::Positions& x, double fps_in, double fps_out) {
  if (!(fps_in > 0) || !std::isfinite(fps_in))
    fail(core::ErrorKind::kInvalidArgument, "fps", "frame rates must be finite and > 0");
  core::Location where;
  where.field = "fps";
  core::check_frame_rate(fps_out, core::ErrorKind::kInvalidArgument, where);
  const Eigen::Index n = x.rows();
  if (n == 0) return x;
  if (fps_in == fps_out) return x;
  const double span = static_cast<double>(n - 1) / fps_in;
  const auto m = core::frame_count(span, fps_out, core::ErrorKind::kInvalidArgument, where);
  core::Positions out(m, 3);
  for (Eigen::Index k = 0; k < m; ++k) {
    const double s = static_cast<double>(k) * fps_in / fps_out;  // source frame index
    auto i = static_cast<Eigen::Index>(std::floor(s));
    if (i >= n - 1) {
      out.row(k) = x.row(n - 1);
      continue;
    }
    const double w = s - static_cast<double>(i);
    out.row(k) = x.row(i) * (1.0 - w) + x.row(i + 1) * w;
  }
  return out;
}

core::Take take_from_world_tracks(const WorldTracks& tr, double fps, const std::string& source) {
  {
    core::Location where;
    where.field = "fps";
    core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  }
  if (!(tr.fps > 0) || !std::isfinite(tr.fps))
    fail(core::ErrorKind::kInvalidArgument, "tracks.fps", "must be finite and > 0");
  if (!(tr.metres_per_unit > 0) || !std::isfinite(tr.metres_per_unit))
    fail(core::ErrorKind::kInvalidArgument, "metres_per_unit", "must be finite and > 0");
  const Eigen::Index n = tr.left_shoulder.rows();
  const std::pair<const core::Positions*, const char*> req[] = {
      {&tr.right_shoulder, "right_shoulder"}, {&tr.left_wrist, "left_wrist"}, {&tr.right_wrist, "right_wrist"}};
  for (const auto& [p, name] : req)
    if (p->rows() != n)
      fail(core::ErrorKind::kInvalidArgument, name,
           "has " + std::to_string(p->rows()) + " frames but left_shoulder has " + std::to_string(n));
  if (static_cast<Eigen::Index>(tr.chest.size()) != n)
    fail(core::ErrorKind::kInvalidArgument, "chest",
         "has " + std::to_string(tr.chest.size()) + " matrices but left_shoulder has " + std::to_string(n) +
             " frames");
  const bool elbows = tr.left_elbow.rows() > 0 || tr.right_elbow.rows() > 0;
  if (elbows && (tr.left_elbow.rows() != n || tr.right_elbow.rows() != n))
    fail(core::ErrorKind::kInvalidArgument, "elbows", "left_elbow and right_elbow need one row per frame");
  if (!tr.left_shoulder.allFinite() || !tr.right_shoulder.allFinite() || !tr.left_wrist.allFinite() ||
      !tr.right_wrist.allFinite())
    fail(core::ErrorKind::kInvalidData, "positions", "contain a non-finite value");
  if (tr.up.norm() < 1e-12) fail(core::ErrorKind::kInvalidArgument, "up", "must not be zero");
  const core::Vec3 up = tr.up.normalized();

  std::vector<core::Mat3> chest(static_cast<std::size_t>(n));
  for (Eigen::Index f = 0; f < n; ++f) {
    if (!tr.chest[static_cast<std::size_t>(f)].allFinite())
      fail(core::ErrorKind::kInvalidData, "chest", "matrix of frame " + std::to_string(f) + " is not finite");
    chest[static_cast<std::size_t>(f)] = orthonormal(tr.chest[static_cast<std::size_t>(f)]);
  }
  // Body axes in the chest's frame (Q's columns).
  core::Vec3 x0, y0;
  core::Mat3 q;
  if (tr.has_rest) {
    const core::Mat3 cr = orthonormal(tr.chest_rest);
    x0 = cr.transpose() * (tr.left_shoulder_rest - tr.right_shoulder_rest);
    y0 = cr.transpose() * up;
  } else {
    x0.setZero();
    y0.setZero();
    for (Eigen::Index f = 0; f < n; ++f) {
      const core::Mat3& c = chest[static_cast<std::size_t>(f)];
      const core::Vec3 d = (tr.left_shoulder.row(f) - tr.right_shoulder.row(f)).transpose();
      if (d.norm() > 0) x0 += c.transpose() * d.normalized();
      y0 += c.transpose() * up;
    }
  }
  if (x0.norm() < 1e-12) fail(core::ErrorKind::kInvalidData, "shoulders", "left and right shoulders coincide");
  x0.normalize();
  y0 -= x0 * x0.dot(y0);
  if (y0.norm() < 1e-9)
    fail(core::ErrorKind::kInvalidData, "shoulders", "the shoulder line is parallel to the up axis");
  y0.normalize();
  q.col(0) = x0;
  q.col(1) = y0;
  q.col(2) = x0.cross(y0);

  core::Positions left(n, 3), right(n, 3);
  for (Eigen::Index f = 0; f < n; ++f) {
    const core::Mat3 bt = (chest[static_cast<std::size_t>(f)] * q).transpose();
    const core::Vec3 o = 0.5 * (tr.left_shoulder.row(f) + tr.right_shoulder.row(f)).transpose();
    left.row(f) = (bt * (tr.left_wrist.row(f).transpose() - o) * tr.metres_per_unit).transpose();
    right.row(f) = (bt * (tr.right_wrist.row(f).transpose() - o) * tr.metres_per_unit).transpose();
  }
  core::Take take;
  take.fps = fps;
  take.source = source;
  take.left = resample_linear(left, tr.fps, fps);
  take.right = resample_linear(right, tr.fps, fps);
  auto arm = [&](const core::Positions& s, const core::Positions& e, const core::Positions& w) {
    std::vector<double> d(static_cast<std::size_t>(n));
    for (Eigen::Index f = 0; f < n; ++f)
      d[static_cast<std::size_t>(f)] =
          elbows ? (e.row(f) - s.row(f)).norm() + (w.row(f) - e.row(f)).norm() : (w.row(f) - s.row(f)).norm();
    return percentile(d, elbows ? 0.5 : 0.99) * tr.metres_per_unit;
  };
  take.left_arm_length = tr.left_arm_length > 0 ? tr.left_arm_length : arm(tr.left_shoulder, tr.left_elbow, tr.left_wrist);
  take.right_arm_length =
      tr.right_arm_length > 0 ? tr.right_arm_length : arm(tr.right_shoulder, tr.right_elbow, tr.right_wrist);
  take.validate();
  return take;
}

core::Take extract_take(const Clip& clip, const ArmJoints& given, double fps) {
  const Skeleton& sk = clip.skeleton;
  const ArmJoints j = resolve_arm_joints(sk.names(), given);
  const int ls = sk.find(j.left_upper_arm), rs = sk.find(j.right_upper_arm);
  const int le = sk.find(j.left_forearm), re = sk.find(j.right_forearm);
  const int lw = sk.find(j.left_hand), rw = sk.find(j.right_hand);
  const int ch = sk.find(j.chest);
  if (clip.frames() < 1) fail(core::ErrorKind::kInvalidData, "frames", "the clip has no frames", sk.source);
  if (!(clip.frame_time > 0)) fail(core::ErrorKind::kInvalidData, "frame_time", "must be > 0", sk.source);
  const Pose pose = forward_kinematics(clip);
  const Eigen::Index n = pose.frames;
  WorldTracks tr;
  tr.fps = 1.0 / clip.frame_time;
  tr.up = sk.up;
  tr.metres_per_unit = sk.metres_per_unit;
  auto track = [&](int joint) {
    core::Positions p(n, 3);
    for (Eigen::Index f = 0; f < n; ++f) p.row(f) = pose.position(f, joint).transpose();
    return p;
  };
  tr.left_shoulder = track(ls);
  tr.right_shoulder = track(rs);
  tr.left_wrist = track(lw);
  tr.right_wrist = track(rw);
  tr.chest.resize(static_cast<std::size_t>(n));
  for (Eigen::Index f = 0; f < n; ++f) tr.chest[static_cast<std::size_t>(f)] = pose.rotation(f, ch);
  // Rest pose: all channels zero; orientations at rest are the identity.
  const core::RowMatrix rest = sk.rest_positions();
  tr.has_rest = true;
  tr.chest_rest.setIdentity();
  tr.left_shoulder_rest = rest.row(ls).transpose();
  tr.right_shoulder_rest = rest.row(rs).transpose();
  auto rest_arm = [&](int s, int e, int w) {
    return ((rest.row(e) - rest.row(s)).norm() + (rest.row(w) - rest.row(e)).norm()) * sk.metres_per_unit;
  };
  tr.left_arm_length = rest_arm(ls, le, lw);
  tr.right_arm_length = rest_arm(rs, re, rw);
  std::string source = sk.source;
  return take_from_world_tracks(tr, fps, source);
}

}  // namespace midimotion::io
