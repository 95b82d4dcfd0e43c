#include "midimotion/core/columns.h"

#include <string>

#include "midimotion/core/error.h"

namespace midimotion::core {

Meter meter_from_columns(const std::vector<double>& beat_s, const std::vector<int>& beat_in_bar,
                         const std::vector<int>& beats_in_bar) {
  Meter meter;
  if (beat_in_bar.size() == beat_s.size() && beats_in_bar.size() == beat_s.size()) {
    for (std::size_t k = 0; k < beat_s.size(); ++k) {
      const int b = beat_in_bar[k], n = beats_in_bar[k];
      if (b < 0 || b > 254 || n < 1 || n > 255)
        throw_invalid_argument("meter[" + std::to_string(k) + "]",
                               "beat_in_bar must be 0..254 and beats_in_bar 1..255");
      meter.push_back(beat_s[k], b, n);
    }
  } else {
    meter.beat_s = beat_s;  // validate() reports the length mismatch
  }
  meter.validate("meter");
  return meter;
}

NoteArrays notes_from_columns(const std::vector<double>& onset_s, const std::vector<double>& offset_s,
                              const std::vector<int>& pitch, const std::vector<int>& velocity,
                              const std::vector<int>& channel) {
  const std::size_t n = onset_s.size();
  if (offset_s.size() != n || pitch.size() != n || velocity.size() != n || channel.size() != n)
    throw_invalid_argument("notes", "onset_s, offset_s, pitch, velocity and channel must have the same length");
  NoteArrays notes;
  notes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int p = pitch[i], v = velocity[i], c = channel[i];
    if (p < 0 || p > 127 || v < 1 || v > 127 || c < 0 || c > 15 || !(offset_s[i] >= onset_s[i]))
      throw_invalid_argument("notes[" + std::to_string(i) + "]",
                             "pitch must be 0..127, velocity 1..127, channel 0..15 and offset_s >= onset_s");
    notes.push_back(onset_s[i], offset_s[i], p, v, c);
  }
  return notes;
}

}  // namespace midimotion::core
