// The SMF data types' small helpers (timing of a song, arrays).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "midimotion/core/limits.h"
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

core::Meter meter_of(const Song& song, int track) {
  core::Meter m;
  if (song.division.smpte || track < 0 || track >= static_cast<int>(song.tracks.size())) return m;
  const detail::Timing timing = timing_of(song, track);
  std::vector<TimeSignature> sigs;
  std::int64_t end = 0;
  for (const auto& ts : song.time_signatures)
    if (song.format != 2 || ts.track == track) sigs.push_back(ts);
  for (std::size_t i = 0; i < song.tracks.size(); ++i)
    if (song.format != 2 || static_cast<int>(i) == track) end = std::max(end, song.tracks[i].end_tick);
  auto seconds = [&](double tick) {  // linear between whole ticks
    const auto whole = static_cast<std::int64_t>(std::floor(tick));
    const double s0 = timing.seconds(whole);
    const double frac = tick - static_cast<double>(whole);
    return frac > 0.0 ? s0 + frac * (timing.seconds(whole + 1) - s0) : s0;
  };
  const double tpq = song.division.ticks_per_quarter;
  int num = 4, den = 4, beat = 0;
  std::size_t next_sig = 0;
  double pos = 0.0;
  while (m.size() < kMaxMeterBeats) {
    bool changed = false;
    while (next_sig < sigs.size() && static_cast<double>(sigs[next_sig].tick) <= pos) {
      num = std::clamp(sigs[next_sig].numerator, 1, 255);
      den = std::max(1, sigs[next_sig].denominator);
      ++next_sig;
      changed = true;
    }
    if (changed) beat = 0;
    if (pos > static_cast<double>(end) && beat == 0 && !m.empty()) {
      m.push_back(seconds(pos), beat, num);
      break;
    }
    m.push_back(seconds(pos), beat, num);
    if (m.beat_s.back() >= core::kMaxDurationS) break;  // no feature is computed past the limit
    const double step = tpq * 4.0 / den;
    const double next = pos + step;
    if (next_sig < sigs.size() && static_cast<double>(sigs[next_sig].tick) < next) {
      pos = static_cast<double>(sigs[next_sig].tick);
    } else {
      pos = next;
      beat = (beat + 1) % num;
    }
  }
  return m;
}

std::int64_t Song::tick_at(double seconds, int track) const { return timing_of(*this, track).tick(seconds); }


namespace {

struct PedalEvent {
  double time_s;
  int channel;
  bool down;
};

// The controller-64 events on the given channels (a bit mask) of the tracks
// that share track `track`'s timeline, in time order (stable; seconds, so
// that a track recorded in seconds only, without ticks, is read too).
std::vector<PedalEvent> pedal_events(const Song& song, int track, unsigned channels) {
  std::vector<PedalEvent> ev;
  for (std::size_t i = 0; i < song.tracks.size(); ++i) {
    if (song.format == 2 && static_cast<int>(i) != track) continue;
    const ControllerArrays& c = song.tracks[i].controllers;
    const std::size_t n = std::min({c.time_s.size(), c.channel.size(), c.controller.size(), c.value.size()});
    for (std::size_t k = 0; k < n; ++k)
      if (c.controller[k] == 64 && c.channel[k] < 16 && (channels >> c.channel[k]) & 1u)
        ev.push_back(PedalEvent{c.time_s[k], c.channel[k], c.value[k] >= 64});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const PedalEvent& a, const PedalEvent& b) { return a.time_s < b.time_s; });
  return ev;
}

}  // namespace

core::Pedal pedal_of(const Song& song, int track) {
  core::Pedal p;
  if (track < 0 || track >= static_cast<int>(song.tracks.size())) return p;
  unsigned channels = 0;
  for (const std::uint8_t ch : song.tracks[static_cast<std::size_t>(track)].notes.channel)
    if (ch < 16) channels |= 1u << ch;
  const double end = song.format == 2 ? song.tracks[static_cast<std::size_t>(track)].end_s : song.duration_s;
  unsigned held = 0;  // the channels holding the pedal
  double since = 0.0;
  for (const PedalEvent& e : pedal_events(song, track, channels)) {
    const unsigned before = held;
    held = e.down ? (held | 1u << e.channel) : (held & ~(1u << e.channel));
    if (!before && held) since = e.time_s;
    if (before && !held && e.time_s > since) p.push_back(since, e.time_s);
  }
  if (held && end > since) p.push_back(since, end);
  return p;
}

}  // namespace midimotion::io
