// Opening a real tracker by the kind a user picks.
#pragma once

#include <memory>
#include <string>

#include "midimotion/capture/device.h"

namespace midimotion::capture {

// `kind` "hydra" (open_hydra(path)) or "isotrak2" / "fastrak"
// (open_polhemus on the tty `path` with `serial`). Throws
// Error(kInvalidArgument), field "kind", for any other kind, and what the
// opener throws (kDevice saying what to check).
std::unique_ptr<Device> open_tracker(const std::string& kind, const std::string& path, const SerialOptions& serial,
                                     std::shared_ptr<Clock> clock);

}  // namespace midimotion::capture
