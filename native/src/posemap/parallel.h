// Internal to posemap: a parallel loop over index ranges, and progress
// reporting shared by its workers.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/progress.h"

namespace midimotion::posemap::detail {

inline int thread_count(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// Calls fn(begin, end) over [0, n) in chunks of `chunk` on `threads` threads
// (the caller's among them). The first exception thrown stops the remaining
// chunks and is rethrown here after every thread has joined.
template <class F>
void parallel_chunks(long n, long chunk, int threads, F&& fn) {
  std::atomic<long> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      for (;;) {
        if (failed.load()) return;
        const long begin = next.fetch_add(chunk);
        if (begin >= n) return;
        fn(begin, std::min(n, begin + chunk));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const long useful = std::max(1L, std::min<long>(threads, (n + chunk - 1) / chunk));
  std::vector<std::thread> pool;
  try {
    for (long t = 1; t < useful; ++t) pool.emplace_back(work);
  } catch (const std::exception&) {
    // A thread that cannot start: the chunks run on the threads there are
    // (a pool left unjoined would end the process).
  }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// Maps each phase's own fraction onto steps 0..1000 and calls the callback
// under a lock; a callback returning false throws Error(kCancelled).
class Progress {
 public:
  explicit Progress(const core::ProgressFn& fn) : fn_(fn) {}
  void report(int phase, double fraction) {
    if (!fn_) return;
    static const double kStart[] = {0.0, 300.0, 700.0, 900.0, 1000.0};
    const long step = static_cast<long>(kStart[phase] + (kStart[phase + 1] - kStart[phase]) *
                                                           std::clamp(fraction, 0.0, 1.0));
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = std::max(last_, step);  // workers finish out of order; steps never go back
    if (!fn_(last_, 1000, static_cast<double>(phase)))
      throw core::Error(core::ErrorKind::kCancelled, "the pose map build was cancelled");
  }

 private:
  const core::ProgressFn& fn_;
  std::mutex mutex_;
  long last_ = 0;
};

}  // namespace midimotion::posemap::detail
