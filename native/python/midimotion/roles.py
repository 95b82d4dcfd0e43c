"""The seven joint roles of a performer's skeleton: the chest and each arm's
upper arm, forearm and hand.

* ``ARM_ROLES``: {side: (upper arm, forearm, hand)} for "left" then
  "right", each arm from the shoulder to the wrist.
* ``ROLES``: the one order of all seven, the chest first, then the left and
  the right arm. Arrays of the seven bones (the native IK's rest and pose
  matrices) are in this order, and the add-on's Bone Mapping lists it.
* ``JOINT_MAP_ROLES``: the same roles in the order of the native joint map's
  fields (``io.detect_arm_joints``: both arms, then the chest), in which the
  ``take`` command lists its options and output and the example set's
  errors list the known roles; derived from the two above.

[D] Names are those of the native joint map (``io.resolve_arm_joints``),
so a role is the same word in C++, the manifest, the CLI and the .blend.
"""

ARM_ROLES = {side: (side + "_upper_arm", side + "_forearm", side + "_hand") for side in ("left", "right")}
ROLES = ("chest",) + ARM_ROLES["left"] + ARM_ROLES["right"]
JOINT_MAP_ROLES = ARM_ROLES["left"] + ARM_ROLES["right"] + ("chest",)
