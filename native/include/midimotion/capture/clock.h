// The clock every capture timestamp is taken on.
//
// Real capture uses SteadyClock (std::chrono::steady_clock: monotonic, never
// jumps with the wall clock). Tests use SimulatedClock, whose sleeps return at
// once and move time forward, so ten minutes of 240 Hz capture run in a
// fraction of a second with exactly the same code path as live capture.
#pragma once

#include <atomic>
#include <memory>

namespace midimotion::capture {

class Clock {
 public:
  virtual ~Clock() = default;
  // Seconds on this clock (only differences mean anything).
  virtual double now() const = 0;
  // Blocks until now() >= t (returns at once if it already is).
  virtual void sleep_until(double t) = 0;
};

// std::chrono::steady_clock in seconds.
class SteadyClock : public Clock {
 public:
  double now() const override;
  void sleep_until(double t) override;
};

// A clock that only moves when someone sleeps on it: sleep_until(t) sets the
// time to t and returns immediately. Safe to use from several threads.
class SimulatedClock : public Clock {
 public:
  explicit SimulatedClock(double start_s = 0.0) : now_(start_s) {}
  double now() const override { return now_.load(); }
  void sleep_until(double t) override;
  void advance(double dt) { sleep_until(now() + dt); }

 private:
  std::atomic<double> now_;
};

std::shared_ptr<Clock> steady_clock();

}  // namespace midimotion::capture
