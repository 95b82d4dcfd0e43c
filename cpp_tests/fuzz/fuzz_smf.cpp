// libFuzzer target for the SMF reader (built by tools/fuzz.sh with
// clang, ASan and UBSan; not part of the GoogleTest suites).
//
// Every input must either parse or throw core::Error with a byte offset
// inside the input; a parsed song must satisfy the reader's promises and
// survive a write -> read round trip with the same notes.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/io/smf.h"

using namespace midimotion;

namespace {

void check(bool ok) {
  if (!ok) std::abort();  // a broken promise: libFuzzer records the input
}

void check_song(const io::Song& s) {
  for (const auto& t : s.tracks) {
    const auto& n = t.notes;
    check(n.offset_s.size() == n.size() && n.pitch.size() == n.size() && n.velocity.size() == n.size() &&
          n.channel.size() == n.size() && t.note_on_tick.size() == n.size() && t.note_off_tick.size() == n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      check(n.pitch[i] <= 127 && n.velocity[i] >= 1 && n.velocity[i] <= 127 && n.channel[i] <= 15);
      check(t.note_off_tick[i] >= t.note_on_tick[i]);
      check(std::isfinite(n.onset_s[i]) && n.offset_s[i] >= n.onset_s[i] && n.onset_s[i] >= 0.0);
      if (i > 0) check(t.note_on_tick[i] >= t.note_on_tick[i - 1]);
    }
    check(t.controllers.time_s.size() == t.controllers.size());
    // The sustain pedal: only on tracks with notes, sorted disjoint intervals.
    check(n.pedal.empty() || !n.empty());
    try {
      n.pedal.validate();
    } catch (const core::Error&) {
      check(false);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (const bool strict : {false, true}) {
    try {
      io::ReadOptions options;
      options.strict = strict;
      const io::Song s = io::parse_smf(data, size, "fuzz.mid", options);
      check_song(s);
      if (strict) continue;
      std::vector<std::uint8_t> bytes;
      try {
        bytes = io::encode_smf(s);
      } catch (const core::Error& e) {
        // Only a gap longer than a delta time can hold is refused.
        check(e.kind() == core::ErrorKind::kInvalidArgument);
        continue;
      }
      const io::Song r = io::parse_smf(bytes.data(), bytes.size(), "round-trip.mid");
      check(r.tracks.size() == std::max<std::size_t>(s.tracks.size(), 1));
      for (std::size_t i = 0; i < s.tracks.size(); ++i) {
        check(r.tracks[i].note_on_tick == s.tracks[i].note_on_tick);
        check(r.tracks[i].note_off_tick == s.tracks[i].note_off_tick);
        check(r.tracks[i].notes.pitch == s.tracks[i].notes.pitch);
      }
    } catch (const core::Error& e) {
      check(e.where().byte_offset >= 0 && e.where().byte_offset <= static_cast<std::int64_t>(size));
      check(e.kind() == core::ErrorKind::kNotFormat || e.kind() == core::ErrorKind::kCorrupt);
    }
  }
  return 0;
}
