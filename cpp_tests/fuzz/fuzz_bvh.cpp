// libFuzzer target: the BVH reader, forward kinematics of what it read, and
// the writer's round trip (format_bvh -> parse_bvh gives the same clip).
#include <cmath>

#include "fuzz_check.h"
#include "midimotion/core/limits.h"
#include "midimotion/io/bvh.h"
#include "midimotion/io/bvh_writer.h"

using namespace midimotion;
using fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  io::Clip clip;
  try {
    clip = io::parse_bvh(fuzz::as_text(data, size), "fuzz.bvh");
  } catch (const core::Error& e) {
    fuzz::check_text_error(e, "fuzz.bvh");
    return 0;
  }
  check(clip.frames() <= core::kMaxFrames && clip.values.allFinite());
  check(clip.values.cols() == clip.skeleton.channel_count());
  check(clip.frame_time > 0 && 1.0 / clip.frame_time <= core::kMaxFrameRate);
  const io::Pose pose = io::forward_kinematics(clip);
  check(pose.frames == clip.frames() && pose.joints == static_cast<int>(clip.skeleton.joints.size()));
  std::string text;
  try {
    text = io::format_bvh(clip);
  } catch (const core::Error& e) {
    check(e.kind() == core::ErrorKind::kInvalidArgument);  // a skeleton BVH cannot express
    return 0;
  }
  const io::Clip again = io::parse_bvh(text, "round-trip.bvh");
  check(again.frames() == clip.frames() && again.skeleton.joints.size() == clip.skeleton.joints.size());
  for (std::size_t j = 0; j < clip.skeleton.joints.size(); ++j)
    check(again.skeleton.joints[j].channels == clip.skeleton.joints[j].channels);
  // Values read back within the writer's stated precision (bvh_writer.h:
  // 9 significant digits, tiny values as 0; rotations in degrees, as read).
  check(again.values.rows() == clip.values.rows() && again.values.cols() == clip.values.cols());
  for (Eigen::Index i = 0; i < clip.values.size(); ++i) {
    const double a = clip.values.data()[i], b = again.values.data()[i];
    check(std::abs(a - b) <= 5.0000001e-9 * std::abs(a) + 5e-13);
  }
  return 0;
}
