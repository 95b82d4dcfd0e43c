// The SMF data types' small helpers (timing of a song, arrays).
#include <vector>

#include "midimotion/io/smf.h"
#include "smf_timing.h"

namespace midimotion::io {

double Division::frames_per_second() const {
  if (!smpte) return 0.0;
  if (smpte_format == 29) return 30000.0 / 1001.0;  // 29.97 drop frame
  return static_cast<double>(smpte_format);
}

std::uint16_t Division::encode() const {
  if (!smpte) return static_cast<std::uint16_t>(ticks_per_quarter & 0x7FFF);
  const auto hi = static_cast<std::uint8_t>(static_cast<std::int8_t>(-smpte_format));
  return static_cast<std::uint16_t>((hi << 8) | (ticks_per_frame & 0xFF));
}

void ControllerArrays::push_back(std::int64_t t, int ch, int number, int v) {
  tick.push_back(t);
  channel.push_back(static_cast<std::uint8_t>(ch));
  controller.push_back(static_cast<std::uint8_t>(number));
  value.push_back(static_cast<std::uint8_t>(v));
}

void ChannelEventArrays::push_back(std::int64_t t, int ch, int k, int v) {
  tick.push_back(t);
  channel.push_back(static_cast<std::uint8_t>(ch));
  key.push_back(static_cast<std::uint8_t>(k));
  value.push_back(static_cast<std::int16_t>(v));
}

std::size_t Song::note_count() const {
  std::size_t n = 0;
  for (const auto& t : tracks) n += t.notes.size();
  return n;
}

namespace {

detail::Timing timing_of(const Song& song, int track) {
  if (song.format != 2) return detail::Timing(song.division, song.tempo_map.data(), song.tempo_map.size());
  std::vector<TempoChange> own;
  for (const auto& t : song.tempo_map)
    if (t.track == track) own.push_back(t);
  return detail::Timing(song.division, own.data(), own.size());
}

}  // namespace

double Song::seconds_at(std::int64_t tick, int track) const { return timing_of(*this, track).seconds(tick); }

std::int64_t Song::tick_at(double seconds, int track) const { return timing_of(*this, track).tick(seconds); }

}  // namespace midimotion::io
