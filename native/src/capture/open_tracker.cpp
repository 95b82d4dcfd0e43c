#include "midimotion/capture/open_tracker.h"

#include "midimotion/core/error.h"

namespace midimotion::capture {

std::unique_ptr<Device> open_tracker(const std::string& kind, const std::string& path, const SerialOptions& serial,
                                     std::shared_ptr<Clock> clock) {
  if (kind == "hydra") return open_hydra(path, std::move(clock));
  if (kind == "isotrak2" || kind == "fastrak") return open_polhemus(kind, path, serial, std::move(clock));
  core::Location where;
  where.field = "kind";
  throw core::Error(core::ErrorKind::kInvalidArgument,
                    "unknown device '" + kind +
                        "' (expected hydra, isotrak2 or fastrak; use fake_device() or replay_device() for the others)",
                    where);
}

}  // namespace midimotion::capture
