// libFuzzer target: the ASF reader and the rest pose of what it read.
#include "fuzz_check.h"
#include "midimotion/io/asf_amc.h"

using namespace midimotion;
using fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const io::Asf asf = io::parse_asf(fuzz::as_text(data, size), "fuzz.asf");
    asf.skeleton.validate();
    check(asf.skeleton.metres_per_unit > 0);
    const core::RowMatrix rest = asf.skeleton.rest_positions();
    check(rest.rows() == static_cast<Eigen::Index>(asf.skeleton.joints.size()));
    // A bone outside the :hierarchy is left out (joint -1) with a warning naming it.
    for (const auto& b : asf.bones) {
      check(b.joint >= -1 && b.joint < static_cast<int>(asf.skeleton.joints.size()));
      if (b.joint < 0) {
        bool warned = false;
        for (const auto& w : asf.warnings) warned = warned || w.where.field == b.name;
        check(warned);
      }
    }
  } catch (const core::Error& e) {
    fuzz::check_text_error(e, "fuzz.asf");
  }
  return 0;
}
