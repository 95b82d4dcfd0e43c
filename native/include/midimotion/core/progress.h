// Progress reporting for long native work (training, batch generation).
//
// The callback receives the step reached, the total (0 if unknown) and a
// value (an error, for training). It returns false to cancel; the work then
// stops at the next check and throws Error(kCancelled). Callbacks may be
// called from worker threads; the Python binding re-acquires the GIL.
#pragma once

#include <functional>

namespace midimotion::core {

using ProgressFn = std::function<bool(long step, long total, double value)>;

}  // namespace midimotion::core
