// A joint hierarchy with animation channels, and forward kinematics.
//
// One representation serves both BVH and Acclaim ASF/AMC:
//   - every joint has an origin (its "head"); a joint's `offset` is the vector
//     from its parent's origin to its own, in the parent's frame at rest, in
//     file units (metres_per_unit converts);
//   - end sites are joints without channels that only mark where a leaf bone
//     ends (BVH "End Site", the tip of a leaf ASF bone);
//   - the local transform of joint j in frame f is
//         T_j(f) = Translate(t_j(f)) * P_j * R_j(f) * P_j^-1
//     where t_j is the offset, with position channels either replacing the
//     offset's components (BVH: Xposition is the absolute local position) or
//     added to them (ASF root: position + TX), P_j is a constant axis rotation
//     (identity for BVH, the bone's `axis` C for ASF) and R_j is the product of
//     the rotation channels: BVH composes them in channel order
//     (R = R(c1) R(c2) R(c3), the first channel outermost); Acclaim evaluates
//     them in the order given (R = R(c3) R(c2) R(c1), the first applied first);
//   - world transforms are parent first: W_j = W_parent * T_j (column vectors,
//     right-handed, angles in radians after `radians_per_unit`).
// At rest (all channels 0) every rotation is the identity, so joint world
// orientations at rest are the identity (ASF bones' directions are global).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/types.h"

namespace midimotion::io {

// One animated degree of freedom of a joint. kLength is Acclaim's `l`
// (translation along the bone); it is read but not applied (a warning says so).
enum class Channel : std::uint8_t { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot, kLength };

// "Xposition", "Zrotation", "l"...
const char* channel_name(Channel c);

enum class EulerConvention : std::uint8_t {
  kChannelOrder,  // BVH: R = R(c1) * R(c2) * R(c3)
  kAppliedInOrder,  // Acclaim: R = R(c3) * R(c2) * R(c1)
};

enum class TranslationMode : std::uint8_t {
  kReplace,  // position channels replace the offset's components (BVH)
  kAdd,      // position channels are added to the offset (ASF root)
};

struct Joint {
  std::string name;
  int parent = -1;                     // index into Skeleton::joints, -1 for the root
  core::Vec3 offset = core::Vec3::Zero();  // parent origin -> this origin, parent frame at rest, file units
  core::Mat3 axis = core::Mat3::Identity();  // P_j above (ASF bone axis C); identity for BVH
  std::vector<Channel> channels;       // in file order
  int first_channel = 0;               // column of channels[0] in Clip::values
  bool end_site = false;               // marks a leaf bone's tip; has no channels
  EulerConvention euler = EulerConvention::kChannelOrder;
  TranslationMode translation = TranslationMode::kReplace;
};

// Joints in parent-first order (a parent's index is below its children's).
struct Skeleton {
  std::vector<Joint> joints;
  double metres_per_unit = 1.0;     // file units -> metres (see each reader for how it is chosen)
  std::string units_note;           // how metres_per_unit was chosen, for the user
  core::Vec3 up = core::Vec3::UnitY();  // the file's up axis (Y for BVH and ASF)
  std::string source;               // path or name it was read from

  int channel_count() const;
  // Index of the joint with this exact name, or -1.
  int find(const std::string& name) const;
  std::vector<std::string> names() const;
  // World position of every joint's origin at rest (J x 3, file units).
  core::RowMatrix rest_positions() const;
  // Largest extent of the rest pose's bounding box (file units): the height of
  // a standing figure.
  double rest_extent() const;
  // Throws InvalidData when parents are not parent-first or channels overlap.
  void validate() const;
};

// A skeleton with its channel values per frame.
struct Clip {
  Skeleton skeleton;
  double frame_time = 1.0 / 120.0;  // seconds per frame
  double radians_per_unit = 3.14159265358979323846 / 180.0;  // rotation channel units
  core::RowMatrix values;           // frames x skeleton.channel_count(), file units
  core::Warnings warnings;

  Eigen::Index frames() const { return values.rows(); }
  double fps() const { return frame_time > 0 ? 1.0 / frame_time : 0.0; }
  // Column of (joint, channel) in `values`, or -1 when the joint lacks it.
  int column(const std::string& joint, Channel c) const;
};

// Forward kinematics of every joint for every frame.
struct Pose {
  Eigen::Index frames = 0;
  int joints = 0;
  // positions[(f * joints + j) * 3 + k]: world position of joint j's origin (file units)
  std::vector<double> positions;
  // rotations[(f * joints + j) * 9 + r * 3 + c]: world orientation, row-major 3x3
  std::vector<double> rotations;

  core::Vec3 position(Eigen::Index f, int j) const {
    const double* p = &positions[(static_cast<std::size_t>(f) * joints + j) * 3];
    return {p[0], p[1], p[2]};
  }
  core::Mat3 rotation(Eigen::Index f, int j) const;
};

// World positions and orientations of every joint per frame. `frame_begin`,
// `frame_end` select a range (end -1 = all). Fast: one pass per frame in
// parent-first order, no allocation per joint.
Pose forward_kinematics(const Clip& clip, Eigen::Index frame_begin = 0, Eigen::Index frame_end = -1);

// The local rotation R_j (without the axis conjugation) of one joint from its
// channel values (file units), as used by forward_kinematics.
core::Mat3 channel_rotation(const Joint& joint, const double* values, double radians_per_unit);

// A rotation matrix about a principal axis (0 x, 1 y, 2 z) by `radians`.
core::Mat3 axis_rotation(int axis, double radians);

}  // namespace midimotion::io
