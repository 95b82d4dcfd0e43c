// libFuzzer target: the AMC reader against a fixed skeleton (every dof kind,
// a root, a chain and a branch), then forward kinematics of the clip.
#include "fuzz_check.h"
#include "midimotion/core/limits.h"
#include "midimotion/io/asf_amc.h"

using namespace midimotion;
using fuzz::check;

namespace {

const char* kSkeleton = R"(:version 1.10
:name fuzz
:units
  mass 1.0
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name lhumerus
     direction 1 0 0
     length 5
     axis 0 0 -90 XYZ
    dof rx ry rz
    limits (-60.0 90.0) (-90.0 90.0) (-inf inf)
  end
  begin
     id 2
     name lradius
     direction 1 0 0
     length 4
     axis 30 0 10 ZYX
    dof rx
    limits (-10 170)
  end
  begin
     id 3
     name rhumerus
     direction -1 0 0
     length 5
     axis 0 0 90 XYZ
    dof rx ry rz l
    limits (-60.0 90.0) (-90.0 90.0) (-inf inf) (0 2)
  end
  begin
     id 4
     name head
     direction 0 1 0
     length 3
     axis 0 0 0 XYZ
    dof tx ty tz
    limits (-1 1) (-1 1) (-1 1)
  end
:hierarchy
  begin
    root lhumerus rhumerus head
    lhumerus lradius
  end
)";

const io::Asf& skeleton() {
  static const io::Asf asf = io::parse_asf(kSkeleton, "fuzz.asf");
  return asf;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const io::Clip clip = io::parse_amc(fuzz::as_text(data, size), "fuzz.amc", skeleton(), 120.0);
    check(clip.frames() >= 1 && clip.frames() <= core::kMaxFrames && clip.values.allFinite());
    check(clip.values.cols() == clip.skeleton.channel_count());
    const io::Pose pose = io::forward_kinematics(clip);
    check(pose.frames == clip.frames());
  } catch (const core::Error& e) {
    fuzz::check_text_error(e, "fuzz.amc");
  }
  return 0;
}
