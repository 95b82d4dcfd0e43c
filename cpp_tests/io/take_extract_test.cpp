// Arm-joint detection for every convention; body frame invariance; peaks
// stay in place when resampling.
#include "midimotion/io/take_extract.h"

#include <gtest/gtest.h>

#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/io/asf_amc.h"
#include "midimotion/io/bvh.h"
#include "test_util.h"

namespace mm = midimotion;
using mm::core::Error;
using mm::io::ArmJoints;

namespace {

void expect_joints(const std::vector<std::string>& names, const std::string& convention, const ArmJoints& want) {
  const ArmJoints j = mm::io::detect_arm_joints(names);
  EXPECT_EQ(j.convention, convention);
  EXPECT_EQ(j.left_upper_arm, want.left_upper_arm) << convention;
  EXPECT_EQ(j.left_forearm, want.left_forearm) << convention;
  EXPECT_EQ(j.left_hand, want.left_hand) << convention;
  EXPECT_EQ(j.right_upper_arm, want.right_upper_arm) << convention;
  EXPECT_EQ(j.right_forearm, want.right_forearm) << convention;
  EXPECT_EQ(j.right_hand, want.right_hand) << convention;
  EXPECT_EQ(j.chest, want.chest) << convention;
}

ArmJoints aj(std::string lu, std::string lf, std::string lh, std::string ru, std::string rf, std::string rh,
             std::string chest) {
  ArmJoints j;
  j.left_upper_arm = lu;
  j.left_forearm = lf;
  j.left_hand = lh;
  j.right_upper_arm = ru;
  j.right_forearm = rf;
  j.right_hand = rh;
  j.chest = chest;
  return j;
}

// A figure: hips (root, walks and turns), chest, two 3-joint arms.
std::string figure(const std::string& motion) {
  std::string arm;
  for (const char* side : {"Left", "Right"}) {
    const double s = side[0] == 'L' ? 1.0 : -1.0;
    arm += std::string("    JOINT ") + side + "Arm\n    {\n      OFFSET " + std::to_string(0.18 * s) +
           " 0.3 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n      JOINT " + side +
           "ForeArm\n      {\n        OFFSET " + std::to_string(0.3 * s) +
           " 0 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n        JOINT " + side +
           "Hand\n        {\n          OFFSET " + std::to_string(0.28 * s) +
           " 0 0\n          CHANNELS 3 Zrotation Xrotation Yrotation\n          End Site\n          {\n"
           "            OFFSET 0.1 0 0\n          }\n        }\n      }\n    }\n";
  }
  return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 1 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
         "Yrotation\n  JOINT Spine1\n  {\n    OFFSET 0 0.2 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n" +
         arm + "  }\n}\nMOTION\n" + motion;
}

// Frames with arm motion; the root walks along a curve and turns when `walk`.
std::string motion(int frames, bool walk) {
  std::string m = "Frames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
  for (int f = 0; f < frames; ++f) {
    const double t = f * 0.01;
    char buf[512];
    const double x = walk ? 2.0 * t : 0.0, z = walk ? std::sin(t) : 0.0, yaw = walk ? 90.0 * t : 0.0;
    const double tilt = walk ? 10.0 * std::sin(3 * t) : 0.0;
    std::snprintf(buf, sizeof buf,
                  "%.17g 1 %.17g %.17g %.17g %.17g  5 %.17g 0  %.17g 20 10  %.17g 0 0  0 0 0  %.17g -10 0  %.17g 0 0  0 0 0\n",
                  x, z, tilt, 0.5 * tilt, yaw, 3 * std::sin(2 * t), -60 + 40 * std::sin(5 * t), 50 * std::sin(3 * t),
                  60 - 30 * std::cos(4 * t), 45 + 20 * std::sin(7 * t));
    m += buf;
  }
  return m;
}

}  // namespace

TEST(DetectArmJoints, EveryConvention) {
  expect_joints({"root", "lowerback", "upperback", "thorax", "lclavicle", "lhumerus", "lradius", "lwrist", "lhand",
                 "rclavicle", "rhumerus", "rradius", "rwrist", "rhand"},
                "cmu_asf", aj("lhumerus", "lradius", "lwrist", "rhumerus", "rradius", "rwrist", "thorax"));
  expect_joints({"hip", "abdomen", "chest", "lCollar", "lShldr", "lForeArm", "lHand", "rCollar", "rShldr", "rForeArm",
                 "rHand"},
                "cmu_bvh_daz", aj("lShldr", "lForeArm", "lHand", "rShldr", "rForeArm", "rHand", "chest"));
  expect_joints({"Hips", "Chest", "Chest2", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist", "RightCollar",
                 "RightShoulder", "RightElbow", "RightWrist"},
                "cmu_bvh_max",
                aj("LeftShoulder", "LeftElbow", "LeftWrist", "RightShoulder", "RightElbow", "RightWrist", "Chest2"));
  expect_joints({"Hips", "Spine", "Spine1", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightShoulder",
                 "RightArm", "RightForeArm", "RightHand"},
                "motionbuilder", aj("LeftArm", "LeftForeArm", "LeftHand", "RightArm", "RightForeArm", "RightHand", "Spine1"));
  expect_joints({"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2", "mixamorig:LeftShoulder",
                 "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightShoulder",
                 "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand"},
                "mixamo",
                aj("mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightArm",
                   "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:Spine2"));
  expect_joints({"Hips", "Chest", "LeftCollar", "LeftUpArm", "LeftLowArm", "LeftHand", "RightCollar", "RightUpArm",
                 "RightLowArm", "RightHand"},
                "biovision", aj("LeftUpArm", "LeftLowArm", "LeftHand", "RightUpArm", "RightLowArm", "RightHand", "Chest"));
  expect_joints({"spine", "spine.001", "spine.002", "spine.003", "shoulder.L", "upper_arm.L", "forearm.L", "hand.L",
                 "shoulder.R", "upper_arm.R", "forearm.R", "hand.R"},
                "rigify", aj("upper_arm.L", "forearm.L", "hand.L", "upper_arm.R", "forearm.R", "hand.R", "spine.003"));
  expect_joints({"root", "DEF-spine.003", "ORG-spine.003", "DEF-upper_arm.L", "ORG-upper_arm.L", "DEF-forearm.L",
                 "ORG-forearm.L", "DEF-hand.L", "ORG-hand.L", "DEF-upper_arm.R", "ORG-upper_arm.R", "DEF-forearm.R",
                 "ORG-forearm.R", "DEF-hand.R", "ORG-hand.R"},
                "rigify",
                aj("ORG-upper_arm.L", "ORG-forearm.L", "ORG-hand.L", "ORG-upper_arm.R", "ORG-forearm.R", "ORG-hand.R",
                   "ORG-spine.003"));
  expect_joints({"DEF-spine.003", "DEF-upper_arm.L", "DEF-forearm.L", "DEF-hand.L", "DEF-upper_arm.R", "DEF-forearm.R",
                 "DEF-hand.R"},
                "rigify",
                aj("DEF-upper_arm.L", "DEF-forearm.L", "DEF-hand.L", "DEF-upper_arm.R", "DEF-forearm.R", "DEF-hand.R",
                   "DEF-spine.003"));
  expect_joints({"root.x", "spine_01.x", "spine_02.x", "shoulder.l", "arm_stretch.l", "forearm_stretch.l", "hand.l",
                 "shoulder.r", "arm_stretch.r", "forearm_stretch.r", "hand.r"},
                "auto_rig_pro",
                aj("arm_stretch.l", "forearm_stretch.l", "hand.l", "arm_stretch.r", "forearm_stretch.r", "hand.r",
                   "spine_02.x"));
  expect_joints({"c_root_master.x", "c_arm_fk.l", "c_forearm_fk.l", "c_hand_fk.l", "c_arm_fk.r", "c_forearm_fk.r",
                 "c_hand_fk.r"},
                "auto_rig_pro",
                aj("c_arm_fk.l", "c_forearm_fk.l", "c_hand_fk.l", "c_arm_fk.r", "c_forearm_fk.r", "c_hand_fk.r",
                   "c_root_master.x"));
  expect_joints({"root", "spine05", "spine04", "spine03", "spine02", "spine01", "clavicle.L", "upperarm01.L",
                 "upperarm02.L", "lowerarm01.L", "lowerarm02.L", "wrist.L", "clavicle.R", "upperarm01.R", "upperarm02.R",
                 "lowerarm01.R", "lowerarm02.R", "wrist.R"},
                "makehuman",
                aj("upperarm01.L", "lowerarm01.L", "wrist.L", "upperarm01.R", "lowerarm01.R", "wrist.R", "spine01"));
  expect_joints({"pelvis", "spine_01", "spine_02", "spine_03", "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l",
                 "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r"},
                "makehuman_game",
                aj("upperarm_l", "lowerarm_l", "hand_l", "upperarm_r", "lowerarm_r", "hand_r", "spine_03"));
  expect_joints({"hips", "spine", "chest", "upperChest", "leftShoulder", "leftUpperArm", "leftLowerArm", "leftHand",
                 "rightShoulder", "rightUpperArm", "rightLowerArm", "rightHand"},
                "vrm",
                aj("leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm", "rightLowerArm", "rightHand",
                   "upperChest"));
  expect_joints({"J_Bip_C_Hips", "J_Bip_C_Spine", "J_Bip_C_Chest", "J_Bip_L_UpperArm", "J_Bip_L_LowerArm",
                 "J_Bip_L_Hand", "J_Bip_R_UpperArm", "J_Bip_R_LowerArm", "J_Bip_R_Hand"},
                "vroid",
                aj("J_Bip_L_UpperArm", "J_Bip_L_LowerArm", "J_Bip_L_Hand", "J_Bip_R_UpperArm", "J_Bip_R_LowerArm",
                   "J_Bip_R_Hand", "J_Bip_C_Chest"));
}

// A generated Rigify rig holds the meta-rig's ORG and DEF bones too: its FK
// controls win, and each arm's IK/FK switch is found.
TEST(DetectArmJoints, GeneratedRigifyRigMapsTheFkControlsAndTheirSwitch) {
  const std::vector<std::string> names = {
      "root", "torso", "chest", "ORG-spine.003", "DEF-spine.003", "ORG-upper_arm.L", "ORG-forearm.L", "ORG-hand.L",
      "DEF-upper_arm.L", "DEF-upper_arm.L.001", "DEF-forearm.L", "DEF-hand.L", "upper_arm_parent.L",
      "MCH-upper_arm_parent.L", "upper_arm_fk.L", "forearm_fk.L", "MCH-hand_fk.L", "hand_fk.L", "ORG-upper_arm.R",
      "ORG-forearm.R", "ORG-hand.R", "upper_arm_parent.R", "upper_arm_fk.R", "forearm_fk.R", "hand_fk.R"};
  expect_joints(names, "rigify_fk",
                aj("upper_arm_fk.L", "forearm_fk.L", "hand_fk.L", "upper_arm_fk.R", "forearm_fk.R", "hand_fk.R",
                   "ORG-spine.003"));
  const auto left = midimotion::io::arm_fk_switch(names, "upper_arm_fk.L");
  EXPECT_EQ(left.bone, "upper_arm_parent.L");
  EXPECT_EQ(left.property, "IK_FK");
  EXPECT_EQ(left.fk_value, 1.0);
  EXPECT_EQ(midimotion::io::arm_fk_switch(names, "upper_arm_fk.R").bone, "upper_arm_parent.R");
  // No switch for other rigs, nor when the switch bone is absent.
  EXPECT_TRUE(midimotion::io::arm_fk_switch(names, "ORG-upper_arm.L").bone.empty());
  EXPECT_TRUE(midimotion::io::arm_fk_switch({"upper_arm_fk.L"}, "upper_arm_fk.L").bone.empty());
}

TEST(DetectArmJoints, TakesAreReadFromTheOrgBonesOfRigifyFkControls) {
  const std::vector<std::string> names = {"ORG-upper_arm.L", "upper_arm_fk.L", "forearm_fk.L", "ORG-forearm.L",
                                          "hand_fk.L", "ORG-hand.L", "upper_arm_fk.R", "forearm_fk.R", "hand_fk.R",
                                          "ORG-spine.003"};
  const auto j = aj("upper_arm_fk.L", "forearm_fk.L", "hand_fk.L", "upper_arm_fk.R", "forearm_fk.R", "hand_fk.R",
                    "ORG-spine.003");
  const auto f = midimotion::io::arm_followers(names, j);
  EXPECT_EQ(f.left_upper_arm, "ORG-upper_arm.L");
  EXPECT_EQ(f.left_forearm, "ORG-forearm.L");
  EXPECT_EQ(f.left_hand, "ORG-hand.L");
  EXPECT_EQ(f.right_hand, "hand_fk.R");  // no ORG-hand.R here: kept
  EXPECT_EQ(f.chest, "ORG-spine.003");
}

TEST(DetectArmJoints, FailureListsTheJoints) {
  try {
    mm::io::detect_arm_joints({"Bone", "Bone.001", "LeftArm"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), mm::core::ErrorKind::kInvalidData);
    EXPECT_NE(e.message().find("Joints found: Bone, Bone.001, LeftArm"), std::string::npos);
  }
}

TEST(DetectArmJoints, OverridesAndUnknownNames) {
  ArmJoints given;
  given.chest = "Spine";
  const auto j = mm::io::resolve_arm_joints(
      {"Hips", "Spine", "Spine1", "LeftArm", "LeftForeArm", "LeftHand", "RightArm", "RightForeArm", "RightHand"}, given);
  EXPECT_EQ(j.chest, "Spine");
  EXPECT_EQ(j.left_hand, "LeftHand");
  EXPECT_EQ(j.convention, "motionbuilder+custom");
  given.left_hand = "Nope";
  EXPECT_THROW(mm::io::resolve_arm_joints({"Hips", "Spine"}, given), Error);
}

TEST(ExtractTake, BodyFrameRemovesWalkingAndTurning) {
  const auto walking = mm::io::parse_bvh(figure(motion(300, true)), "walk.bvh", {1.0});
  auto fixed = walking;
  for (int k = 0; k < 6; ++k) fixed.values.col(k).setZero();  // root fixed at the origin, not turning
  const auto a = mm::io::extract_take(walking, {}, 100.0);
  const auto b = mm::io::extract_take(fixed, {}, 100.0);
  ASSERT_EQ(a.frames(), 300);
  EXPECT_LT((a.left - b.left).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.right - b.right).cwiseAbs().maxCoeff(), 1e-12);
  // The hands do move (the test is not vacuous) and sit on their own side.
  EXPECT_GT((a.left.rowwise() - a.left.colwise().mean()).norm(), 1.0);
  EXPECT_GT(a.left.col(0).minCoeff(), 0.0);
  EXPECT_LT(a.right.col(0).maxCoeff(), 0.0);
  EXPECT_NEAR(a.left_arm_length, 0.58, 1e-12);
  EXPECT_NEAR(a.right_arm_length, 0.58, 1e-12);
}

TEST(ExtractTake, RestPoseAxes) {
  // At rest the left hand is straight out to the performer's left (+x).
  const auto clip = mm::io::parse_bvh(figure("Frames: 1\nFrame Time: 0.1\n" + std::string(30, ' ') +
                                             "0 1 0 0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n"),
                                      "rest.bvh", {1.0});
  const auto t = mm::io::extract_take(clip, {}, 10.0);
  EXPECT_LT((t.left.row(0) - Eigen::RowVector3d(0.18 + 0.58, 0, 0)).norm(), 1e-12);
  EXPECT_LT((t.right.row(0) - Eigen::RowVector3d(-0.18 - 0.58, 0, 0)).norm(), 1e-12);
}

TEST(ExtractTake, ChestRotationWithoutRestMatchesRestWhenUpright) {
  // World tracks of a turning body: with and without rest data the same take.
  mm::io::WorldTracks tr;
  tr.fps = 50;
  const int n = 100;
  for (auto* p : {&tr.left_shoulder, &tr.right_shoulder, &tr.left_wrist, &tr.right_wrist}) p->resize(n, 3);
  tr.up = mm::core::Vec3::UnitZ();
  for (int f = 0; f < n; ++f) {
    const mm::core::Mat3 yaw = mm::io::axis_rotation(2, 0.05 * f);
    const mm::core::Vec3 at(0.01 * f, 0.02 * f, 1.4);
    tr.chest.push_back(yaw);
    tr.left_shoulder.row(f) = (at + yaw * mm::core::Vec3(0.2, 0, 0)).transpose();
    tr.right_shoulder.row(f) = (at + yaw * mm::core::Vec3(-0.2, 0, 0)).transpose();
    tr.left_wrist.row(f) = (at + yaw * mm::core::Vec3(0.3, -0.3 - 0.1 * std::sin(0.2 * f), 0.1)).transpose();
    tr.right_wrist.row(f) = (at + yaw * mm::core::Vec3(-0.3, -0.4, 0.2)).transpose();
  }
  const auto a = mm::io::take_from_world_tracks(tr, 50);
  tr.has_rest = true;
  tr.left_shoulder_rest = mm::core::Vec3(0.2, 0, 1.4);
  tr.right_shoulder_rest = mm::core::Vec3(-0.2, 0, 1.4);
  const auto b = mm::io::take_from_world_tracks(tr, 50);
  EXPECT_LT((a.left - b.left).cwiseAbs().maxCoeff(), 1e-12);
  // Blender axes: x left, up = z, forward = x cross z = -y -> body z = -world y.
  EXPECT_NEAR(a.left(0, 0), 0.3, 1e-12);
  EXPECT_NEAR(a.left(0, 1), 0.1, 1e-12);
  EXPECT_NEAR(a.left(0, 2), 0.3, 1e-12);
  EXPECT_NEAR(a.right_arm_length, std::sqrt(0.1 * 0.1 + 0.4 * 0.4 + 0.2 * 0.2), 1e-9);
}

TEST(Resample, KeepsPeaksInPlace) {
  // Peaks of a signal sampled at 120 fps stay at their times at 60, 50 and 30 fps.
  const double fps_in = 120.0;
  const int n = 1200;
  mm::core::Positions x(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = i / fps_in;
    x.row(i) << std::exp(-std::pow((t - 2.5) / 0.15, 2)), std::exp(-std::pow((t - 7.3) / 0.2, 2)), std::sin(t);
  }
  for (double fps : {60.0, 50.0, 30.0}) {
    const auto y = mm::io::resample_linear(x, fps_in, fps);
    EXPECT_EQ(y.rows(), static_cast<Eigen::Index>(std::floor((n - 1) / fps_in * fps + 1e-9)) + 1);
    Eigen::Index i0, i1;
    y.col(0).maxCoeff(&i0);
    y.col(1).maxCoeff(&i1);
    EXPECT_LE(std::abs(i0 / fps - 2.5), 0.5 / fps) << fps;
    EXPECT_LE(std::abs(i1 / fps - 7.3), 0.5 / fps) << fps;
    // Values at shared instants are the source's.
    EXPECT_DOUBLE_EQ(y(0, 2), x(0, 2));
    EXPECT_NEAR(y(static_cast<Eigen::Index>(fps), 2), std::sin(1.0), 1e-4);
  }
}

TEST(ExtractTake, CmuClipWithRootFixedGivesTheSameHandPaths) {
  MIDIMOTION_REQUIRE_SHARED_DATA();
  const auto dir = mm::testing::shared_data_dir() / "mocap";
  const auto asf = mm::io::read_asf((dir / "cmu_05.asf").string());
  const auto clip = mm::io::read_amc((dir / "cmu_05_02.amc").string(), asf);  // pirouettes: turns a lot
  auto fixed = clip;
  for (int k = 0; k < 6; ++k) fixed.values.col(k).setZero();  // root TX TY TZ RX RY RZ
  const auto a = mm::io::extract_take(clip, {}, 60.0);
  const auto b = mm::io::extract_take(fixed, {}, 60.0);
  ASSERT_EQ(a.frames(), b.frames());
  EXPECT_LT((a.left - b.left).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.right - b.right).cwiseAbs().maxCoeff(), 1e-9);
  // The root really turns and travels in this clip.
  const auto col = clip.column("root", mm::io::Channel::kYrot);
  EXPECT_GT(clip.values.col(col).maxCoeff() - clip.values.col(col).minCoeff(), 90.0);
}
