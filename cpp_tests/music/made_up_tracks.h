// Made-up tracks shared by the music tests.
#pragma once

#include <cstdint>

#include "midimotion/core/rng.h"
#include "midimotion/core/types.h"

namespace midimotion::test {

// A made-up 20 s track with chords, rests, leaps and loudness changes; the
// notes of a chord begin roll_s apart (0: together).
inline core::NoteArrays random_track(std::uint64_t seed, double roll_s = 0.0) {
  core::Rng rng(seed);
  core::NoteArrays n;
  double t = 0.3;
  while (t < 20.0) {
    const int chord = rng.uniform() < 0.3 ? 3 : 1;
    const int base = 48 + static_cast<int>(rng.below(30));
    const double len = 0.1 + 0.6 * rng.uniform();
    for (int c = 0; c < chord; ++c)
      n.push_back(t + roll_s * c, t + len, base + 4 * c, 30 + static_cast<int>(rng.below(97)), 0);
    t += 0.12 + (rng.uniform() < 0.1 ? 1.5 : 0.4) * rng.uniform();
  }
  return n;
}

}  // namespace midimotion::test
