"""The bone roles of an arm mapping, as named by the native detect_arm_joints.

One tuple for every mapping in the add-on (takes read from an armature, and
generation onto a rig): (key, label, description)."""

BONE_ROLES = (
    ("chest", "Chest", "The body-frame bone (chest, thorax or spine top): positions are relative to it"),
    ("left_upper_arm", "Left Upper Arm", "Bone whose head is at the left shoulder"),
    ("left_forearm", "Left Forearm", "Bone whose head is at the left elbow"),
    ("left_hand", "Left Hand", "Bone whose head is at the left wrist"),
    ("right_upper_arm", "Right Upper Arm", "Bone whose head is at the right shoulder"),
    ("right_forearm", "Right Forearm", "Bone whose head is at the right elbow"),
    ("right_hand", "Right Hand", "Bone whose head is at the right wrist"),
)
