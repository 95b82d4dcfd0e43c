#include "midimotion/capture/clock.h"

#include <chrono>
#include <thread>

namespace midimotion::capture {

double SteadyClock::now() const {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

void SteadyClock::sleep_until(double t) {
  const double dt = t - now();
  if (dt > 0) std::this_thread::sleep_for(std::chrono::duration<double>(dt));
}

void SimulatedClock::sleep_until(double t) {
  double cur = now_.load();
  while (cur < t && !now_.compare_exchange_weak(cur, t)) {
  }
}

std::shared_ptr<Clock> steady_clock() {
  static std::shared_ptr<Clock> clock = std::make_shared<SteadyClock>();
  return clock;
}

}  // namespace midimotion::capture
