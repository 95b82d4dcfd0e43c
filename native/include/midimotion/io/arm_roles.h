// The fields of ArmJoints by name, as a mapping passes them in ("roles"): the
// one list of the names callers outside C++ use for them.
#pragma once

#include <string>
#include <vector>

#include "midimotion/io/take_extract.h"

namespace midimotion::io {

// "convention", then the seven joint roles in ArmJoints' order:
// left_upper_arm, left_forearm, left_hand, right_upper_arm, right_forearm,
// right_hand, chest.
const std::vector<std::string>& arm_joint_fields();

// The field of `j` named `name` (one of arm_joint_fields()), or null.
std::string* arm_joint_field(ArmJoints& j, const std::string& name);
const std::string* arm_joint_field(const ArmJoints& j, const std::string& name);

}  // namespace midimotion::io
