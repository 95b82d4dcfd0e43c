// Recording MIDI played against an animation (SPEC 6, thesis B.4).
//
// The MidiRecorder owns a thread that reads a MIDI device (midi_input.h),
// keeps every raw byte (a raw recording, device_kind "midi") and every
// decoded channel message with its arrival time on the capture clock. The
// caller never blocks: poll() hands over new messages. If the device
// vanishes, the thread stops, everything recorded so far stays and status()
// says "disconnected" with a warning; any error of the device ends the thread
// the same way with state "failed".
//
// Timeline: the owner ties the capture clock to its own time (the scene's
// playback time, seconds) with anchor(): "timeline time T is now". A
// message's timeline time is T + (arrival - clock time of the anchor), using
// the latest anchor at or before its arrival (the first one for earlier
// messages). [D] Anchors, not a per-frame mapping: playback keeps real time,
// while the frame the UI sees is quantised to whole frames; re-anchoring is
// for playback that restarts.
//
// A take (the messages between two timeline times) becomes an io::Song of
// one track with the tempo the user picked; notes keep their exact seconds
// until encode_smf turns them into ticks (at most half a tick away).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "midimotion/capture/midi_input.h"
#include "midimotion/io/smf.h"

namespace midimotion::capture {

struct MidiRecorderStatus {
  std::string state = "idle";  // idle, running, stopped, ended, disconnected, failed
  std::uint64_t messages = 0;  // channel messages kept
  std::uint64_t raw_bytes = 0;
  std::uint64_t realtime_bytes = 0, sysex_messages = 0, system_common = 0, stray_bytes = 0;
  double last_time_s = 0.0;    // arrival of the newest message, capture clock
  std::string message;         // why it stopped, when it did not stop on request
  core::Warnings warnings;
};

// How a take becomes a song.
struct MidiTakeOptions {
  double begin_s = 0.0;          // timeline time of music time 0
  double end_s = 1e300;          // timeline time the take ends (held notes end here)
  double bpm = 120.0;            // the tempo written to the file, 1..1000
  int ticks_per_quarter = 960;   // 24..32767
  int numerator = 4, denominator = 4;  // time signature written at tick 0
  std::string name = "Recorded MIDI";  // the track's name
  template <class V>
  void visit(V&& v) {
    v("begin_s", begin_s);
    v("end_s", end_s);
    v("bpm", bpm);
    v("ticks_per_quarter", ticks_per_quarter);
    v("numerator", numerator);
    v("denominator", denominator);
    v("name", name);
  }
  void validate() const;
};

// The song of messages already on the timeline (time_s = timeline seconds):
// messages in [begin_s, end_s] are kept, at time_s - begin_s. Notes pair
// note-on with the next note-off (or note-on velocity 0) of the same channel
// and pitch, first in first out; a note still held at end_s ends there
// (warned); note-offs without a note-on and notes that started before begin_s
// are left out (warned, counted). Controllers, program changes, pitch bends
// and pressure are kept. The song's duration is end_s - begin_s (or the last
// message, when end_s is open).
io::Song song_from_midi(const std::vector<MidiMessage>& timeline_messages, const MidiTakeOptions& options);

class MidiRecorder {
 public:
  MidiRecorder(std::unique_ptr<Device> device, std::shared_ptr<Clock> clock, double read_timeout_s = 0.02);
  ~MidiRecorder();
  MidiRecorder(const MidiRecorder&) = delete;
  MidiRecorder& operator=(const MidiRecorder&) = delete;

  const DeviceInfo& device_info() const { return info_; }
  // Starts the device and the reading thread. Throws the device's error.
  void start();
  // Stops the thread and the device; what was recorded stays. Safe to call twice.
  void stop();
  bool running() const { return running_.load(); }
  double now() const { return clock_->now(); }

  // Ties timeline time `timeline_s` to clock time `clock_s` (now() when omitted).
  void anchor(double timeline_s);
  void anchor_at(double clock_s, double timeline_s);
  // The timeline time of a clock time (throws InvalidData before any anchor).
  double timeline_time(double clock_s) const;

  // Moves the messages that arrived since the last poll to `out` (clock times).
  std::size_t poll(std::vector<MidiMessage>& out);
  // Forgets everything recorded (the start of a new take); keeps running.
  void clear();

  MidiRecorderStatus status() const;
  std::vector<MidiMessage> messages() const;           // clock times
  std::vector<MidiMessage> timeline_messages() const;  // timeline times
  io::RawRecording raw_recording() const;
  io::Song take(const MidiTakeOptions& options) const { return song_from_midi(timeline_messages(), options); }

 private:
  void run();
  void read_loop();  // on the thread; throws what run() reports
  void finish(const std::string& state, const std::string& why);

  std::unique_ptr<Device> device_;
  std::shared_ptr<Clock> clock_;
  double read_timeout_s_;
  DeviceInfo info_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};

  mutable std::mutex mutex_;  // guards everything below
  MidiParserState parser_;
  std::vector<MidiMessage> history_;
  std::size_t polled_ = 0;
  io::RawRecording raw_;
  std::uint64_t raw_bytes_ = 0;
  std::vector<std::pair<double, double>> anchors_;  // (clock_s, timeline_s), by clock time
  std::string state_ = "idle";
  std::string message_;
  core::Warnings warnings_;
};

}  // namespace midimotion::capture
