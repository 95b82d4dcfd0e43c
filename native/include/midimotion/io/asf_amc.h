// Acclaim ASF (skeleton) and AMC (motion) files, as the CMU database uses them.
//
// ASF: :version, :name, :units (mass, length, angle deg|rad), :documentation,
// :root (order, axis, position, orientation), :bonedata (begin/end blocks with
// id, name, direction, length, axis + order, dof, limits; unknown keywords
// ignored), :hierarchy (parent then children per line), :skin. '#' starts a
// comment; '(' ')' ',' count as blanks.
// AMC: '#' comment lines and ':' keywords (:FULLY-SPECIFIED, :DEGREES,
// :RADIANS) at the head, then per frame its number and one line per bone
// (name and one value per dof of that bone in the ASF, any subset of
// tx ty tz rx ry rz l, in the ASF's order).
//
// Forward kinematics (Acclaim): with C = the bone's axis rotation (applied in
// the axis order given) and M = the dof rotations applied in the order given,
// a bone's world orientation is W = W_parent * C * M * C^-1; the bone starts
// at its parent's end and ends `length` along W * direction (direction is
// global, at rest). The root is placed at position + (TX, TY, TZ), its
// orientation offset acts as its C. In the Skeleton (skeleton.h) each bone is a
// joint whose origin is the bone's start; a child's offset is its parent's
// length * direction; every leaf bone gets an end site "<bone>_End" at its
// tip; joint 0 is "root".
// Units: values stay in file units; Skeleton::metres_per_unit converts. By
// default the CMU convention: metres = value / length_unit * 0.0254 (CMU
// skeletons say "length 0.45": lengths are inches times 0.45), when the
// length unit is not 1; with length 1 the rest figure's extent E decides:
// E <= 5 metres, E <= 100 inches, E <= 400 centimetres, else millimetres.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "midimotion/io/skeleton.h"

namespace midimotion::io {

struct AsfBone {
  int id = 0;
  std::string name;
  core::Vec3 direction = core::Vec3::UnitY();  // global, normalised as read
  double length = 0.0;                          // file units
  core::Vec3 axis_angles = core::Vec3::Zero();  // x, y, z in the file's angle unit
  std::string axis_order = "XYZ";               // order the axis rotations are applied in
  std::vector<Channel> dof;                     // in file (and AMC) order
  std::vector<std::pair<double, double>> limits;  // per dof (lower, upper), may be +-inf
  std::string parent;                           // "root" or a bone name
  int joint = -1;                               // index in Asf::skeleton
};

struct AsfOptions {
  double metres_per_unit = 0.0;  // 0 = decide as described above
};

struct Asf {
  std::string version, name, documentation;
  double mass_unit = 1.0, length_unit = 1.0;
  bool degrees = true;                     // :units angle
  std::vector<Channel> root_order;         // e.g. TX TY TZ RX RY RZ
  std::string root_axis = "XYZ";           // order of the root orientation angles
  core::Vec3 root_position = core::Vec3::Zero();
  core::Vec3 root_orientation = core::Vec3::Zero();
  std::vector<AsfBone> bones;              // in :bonedata order
  Skeleton skeleton;                       // joints as described above
  core::Warnings warnings;

  const AsfBone* bone(const std::string& name) const;
};

Asf read_asf(const std::string& path, const AsfOptions& options = {});
Asf parse_asf(const std::string& text, const std::string& name, const AsfOptions& options = {});

// Reads an AMC for this skeleton; `fps` is the capture rate (AMC files do not
// say it; CMU captures at 120). Errors name the line: unknown bone, wrong value
// count, a frame missing a bone (a truncated file), a non-number.
Clip read_amc(const std::string& path, const Asf& asf, double fps = 120.0);
Clip parse_amc(const std::string& text, const std::string& name, const Asf& asf, double fps = 120.0);

// The rotation of Euler angles (radians) applied in `order` (e.g. "XYZ":
// x first, so R = Rz Ry Rx). Throws InvalidArgument on a bad order.
core::Mat3 acclaim_rotation(const core::Vec3& radians, const std::string& order);

}  // namespace midimotion::io
