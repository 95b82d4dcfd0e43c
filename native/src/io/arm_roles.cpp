#include "midimotion/io/arm_roles.h"

namespace midimotion::io {

const std::vector<std::string>& arm_joint_fields() {
  static const std::vector<std::string> names = {"convention",      "left_upper_arm", "left_forearm",
                                                 "left_hand",       "right_upper_arm", "right_forearm",
                                                 "right_hand",      "chest"};
  return names;
}

const std::string* arm_joint_field(const ArmJoints& j, const std::string& name) {
  const std::string* fields[] = {&j.convention,      &j.left_upper_arm, &j.left_forearm, &j.left_hand,
                                 &j.right_upper_arm, &j.right_forearm,  &j.right_hand,  &j.chest};
  const auto& names = arm_joint_fields();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (name == names[k]) return fields[k];
  return nullptr;
}

std::string* arm_joint_field(ArmJoints& j, const std::string& name) {
  return const_cast<std::string*>(arm_joint_field(static_cast<const ArmJoints&>(j), name));
}

}  // namespace midimotion::io
