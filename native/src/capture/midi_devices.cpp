// MIDI devices without hardware: the fake keyboard and the replay of raw MIDI recordings.
#include <algorithm>
#include <cmath>

#include "midimotion/capture/midi_input.h"
#include "midimotion/core/rng.h"
#include "internal.h"

namespace midimotion::capture {

namespace {

using internal::invalid;

// One delivery of the fake: bytes that arrive together at `at` seconds after start.
struct Delivery {
  double at = 0.0;
  std::vector<std::uint8_t> bytes;
};

std::vector<Delivery> fake_deliveries(const FakeMidiOptions& o) {
  const std::vector<double> arrivals = fake_midi_arrivals(o);
  std::vector<Delivery> out;
  if (o.send_sysex)  // an identity reply, as keyboards send when asked
    out.push_back({0.0, {0xF0, 0x7E, 0x7F, 0x06, 0x02, 0x41, 0x10, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0xF7}});
  std::uint8_t last_status = 0;
  for (std::size_t i = 0; i < o.script.size(); ++i) {
    std::vector<std::uint8_t> b = encode_midi_message(o.script[i]);
    if (o.running_status && b[0] == last_status) b.erase(b.begin());
    last_status = o.script[i].status;
    const bool interleave = o.interleave_realtime && b.size() > 1;
    if (interleave && i % 4 == 3) b.insert(b.begin() + 1, 0xF8);
    if (interleave && i % 7 == 6) {
      out.push_back({arrivals[i], std::vector<std::uint8_t>(b.begin(), b.begin() + 1)});
      b.erase(b.begin());
    }
    out.push_back({arrivals[i], std::move(b)});
  }
  return out;
}

class FakeMidiDevice : public internal::ClockedDevice {
 public:
  FakeMidiDevice(FakeMidiOptions o, std::shared_ptr<Clock> clock)
      : ClockedDevice(std::move(clock)), o_(std::move(o)) {
    o_.validate();
    deliveries_ = fake_deliveries(o_);
    end_s_ = std::max(o_.duration_s, deliveries_.empty() ? 0.0 : deliveries_.back().at);
    info_.kind = "midi";
    info_.backend = "fake";
    info_.name = "Fake keyboard (" + std::to_string(o_.script.size()) + " scripted messages)";
    info_.sensors = 1;
  }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    if (not_started("the fake keyboard")) return ReadStatus::kDisconnected;
    const double limit = clock_->now() + timeout_s;
    while (true) {
      const bool have = next_ < deliveries_.size();
      const double due = start_ + (have ? deliveries_[next_].at : end_s_);
      if (o_.disconnect_at_s >= 0 && start_ + o_.disconnect_at_s <= due) {
        if (!wait_until(start_ + o_.disconnect_at_s, limit)) return ReadStatus::kOk;
        message_ = "the fake keyboard disconnected at " + std::to_string(o_.disconnect_at_s) + " s";
        return ReadStatus::kDisconnected;
      }
      if (!have) {
        if (!wait_until(due, limit)) return ReadStatus::kOk;
        return out.empty() ? ReadStatus::kEnded : ReadStatus::kOk;
      }
      if (!wait_until(due, limit)) return ReadStatus::kOk;
      const double stamp = o_.realtime ? clock_->now() : due;
      out.push_back({stamp, io::RawChunk::kBytes, deliveries_[next_].bytes});
      ++next_;
      if (!o_.realtime) return ReadStatus::kOk;
    }
  }

 private:
  void rewind() override { next_ = 0; }

  // Sleeps until `t` unless that is past `limit` (then sleeps to the limit
  // and returns false). Without realtime, never waits.
  bool wait_until(double t, double limit) {
    if (!o_.realtime) return true;
    if (t > limit) {
      clock_->sleep_until(limit);
      return false;
    }
    clock_->sleep_until(t);
    return true;
  }

  FakeMidiOptions o_;
  std::vector<Delivery> deliveries_;
  double end_s_ = 0.0;
  std::size_t next_ = 0;
};

class MidiReplayDevice : public internal::RecordingPlayer {
 public:
  MidiReplayDevice(io::RawRecording rec, ReplayOptions o, std::shared_ptr<Clock> clock, std::string path)
      : RecordingPlayer(std::move(rec), o, std::move(clock)) {
    if (rec_.device_kind != "midi") {
      core::Location where;
      where.path = path;
      where.field = "device_kind";
      throw core::Error(core::ErrorKind::kInvalidData,
                        "this raw recording is of a '" + rec_.device_kind + "' tracker, not of MIDI input", where);
    }
    if (!(o_.speed >= 0) || !std::isfinite(o_.speed)) throw invalid("speed", "must be a finite number >= 0");
    info_.kind = "midi";
    info_.backend = "replay";
    info_.path = std::move(path);
    info_.name = "Replay of " + (rec_.device_name.empty() ? std::string("MIDI input") : rec_.device_name);
    info_.sensors = 1;
  }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    if (not_started("the replay")) return ReadStatus::kDisconnected;
    const double limit = clock_->now() + timeout_s;
    while (next_ < rec_.chunks.size()) {
      const io::RawChunk& c = rec_.chunks[next_];
      if (o_.speed > 0) {
        const double due = start_ + (c.time_s - rec_.chunks.front().time_s) / o_.speed;
        if (due > limit) {
          clock_->sleep_until(limit);
          return ReadStatus::kOk;
        }
        clock_->sleep_until(due);
      }
      ++next_;
      if (internal::is_disconnection(c, message_)) return ReadStatus::kDisconnected;
      if (c.kind == io::RawChunk::kEvent) continue;
      io::RawChunk copy = c;
      if (!o_.keep_times) copy.time_s = clock_->now();
      out.push_back(std::move(copy));
      if (o_.speed == 0) return ReadStatus::kOk;
    }
    return out.empty() ? ReadStatus::kEnded : ReadStatus::kOk;
  }

};

}  // namespace

void FakeMidiOptions::validate() const {
  if (!(jitter_s >= 0 && jitter_s <= 1)) throw invalid("jitter_s", "must be 0..1 s");
  if (!(duration_s >= 0) || !std::isfinite(duration_s)) throw invalid("duration_s", "must be a finite number >= 0");
  if (!std::isfinite(disconnect_at_s)) throw invalid("disconnect_at_s", "must be finite (< 0: never)");
  for (std::size_t i = 0; i < script.size(); ++i) {
    const auto& m = script[i];
    const std::string f = "script[" + std::to_string(i) + "]";
    if (m.status < 0x80 || m.status > 0xEF) throw invalid(f + ".status", "must be a channel message, 0x80..0xEF");
    if (m.data1 > 127 || m.data2 > 127) throw invalid(f, "data bytes must be 0..127");
    if (!(m.time_s >= 0) || !std::isfinite(m.time_s) || (i > 0 && m.time_s < script[i - 1].time_s))
      throw invalid(f + ".time_s", "times must be finite, >= 0 and non-decreasing");
  }
}

std::vector<double> fake_midi_arrivals(const FakeMidiOptions& o) {
  o.validate();
  core::Rng rng(o.seed);
  std::vector<double> at(o.script.size());
  double last = 0.0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double jitter = o.jitter_s > 0 ? rng.uniform(0.0, o.jitter_s) : 0.0;
    last = std::max(last, o.script[i].time_s + jitter);
    at[i] = last;
  }
  return at;
}

std::vector<MidiMessage> fake_midi_script(int notes, double step_s, double start_s, int channel) {
  if (notes < 0 || notes > 100000) throw invalid("notes", "must be 0..100000");
  if (!(step_s > 0) || !(start_s >= 0)) throw invalid("step_s", "step must be > 0 s and start >= 0 s");
  if (channel < 0 || channel > 15) throw invalid("channel", "must be 0..15");
  const auto ch = static_cast<std::uint8_t>(channel);
  std::vector<MidiMessage> s;
  const int contour[8] = {0, 2, 4, 5, 7, 5, 4, 2};
  for (int i = 0; i < notes; ++i) {
    const double t = start_s + i * step_s;
    const auto pitch = static_cast<std::uint8_t>(60 + contour[i % 8] + 12 * ((i / 8) % 2));
    const auto vel = static_cast<std::uint8_t>(40 + (i * 37) % 61);
    if (i == notes / 2) s.push_back({t, static_cast<std::uint8_t>(0xB0 | ch), 64, 127});  // sustain down
    s.push_back({t, static_cast<std::uint8_t>(0x90 | ch), pitch, vel});
    if (i % 5 == 2) s.push_back({t + 0.3 * step_s, static_cast<std::uint8_t>(0xE0 | ch), 0, 72});  // bend up
    if (i % 5 == 2) s.push_back({t + 0.6 * step_s, static_cast<std::uint8_t>(0xE0 | ch), 0, 64});  // centre
    // note-off as note-on velocity 0 (what running status keyboards send)
    s.push_back({t + 0.8 * step_s, static_cast<std::uint8_t>(0x90 | ch), pitch, 0});
  }
  if (notes > 0) s.push_back({start_s + notes * step_s, static_cast<std::uint8_t>(0xB0 | ch), 64, 0});
  std::stable_sort(s.begin(), s.end(), [](const MidiMessage& a, const MidiMessage& b) { return a.time_s < b.time_s; });
  return s;
}

std::unique_ptr<Device> make_fake_midi_device(const FakeMidiOptions& options, std::shared_ptr<Clock> clock) {
  return std::make_unique<FakeMidiDevice>(options, std::move(clock));
}

std::unique_ptr<Device> make_midi_replay_device(io::RawRecording recording, const ReplayOptions& options,
                                                std::shared_ptr<Clock> clock, std::string path) {
  return std::make_unique<MidiReplayDevice>(std::move(recording), options, std::move(clock), std::move(path));
}

}  // namespace midimotion::capture
