// Seeded random numbers that give the same sequence on every platform.
//
// The standard library's distributions are implementation-defined, so a model
// trained or a motion generated with one seed would differ between compilers.
// Rng uses xoshiro256** seeded through splitmix64 and its own distributions.
#pragma once

#include <cstdint>

namespace midimotion::core {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  std::uint64_t next_u64();
  double uniform();                        // [0, 1)
  double uniform(double lo, double hi);    // [lo, hi)
  std::uint64_t below(std::uint64_t n);    // [0, n), unbiased; n > 0
  double normal();                         // standard normal (Marsaglia polar)
  double normal(double mean, double stddev);

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace midimotion::core
