// MIDI input: a keyboard played while an animation runs (SPEC 6, thesis B.4).
//
// MIDI devices use the capture Device interface (device.h): a device delivers
// raw MIDI bytes as io::RawChunk, stamped on the capture clock when they
// arrive, so the same raw recordings, recorder thread pattern and replay work
// as for the trackers. DeviceInfo::kind is "midi" for all of them; decoding
// is decode_midi_bytes below, not capture::make_decoder.
//
// Backends:
//   "alsa"    the ALSA sequencer (Linux; libasound2). One input port of a
//             client, subscribed to by our own client "MIDI Motion".
//   "fake"    a scripted performance (jitter, running status, interleaved
//             realtime bytes, a sysex, a disconnection), for tests and demos
//   "replay"  a raw MIDI recording played back as if live
//
// [D] ALSA through libasound2 directly, not RtMidi: the sequencer's poll
//     descriptors give Device::read its timeout without a second thread,
//     we stamp arrival on our own capture clock (RtMidi stamps deltas on its
//     own), and libasound2 is already what RtMidi would load on Linux.
// [D] The sequencer delivers parsed events; they are turned back into MIDI
//     bytes (snd_midi_event_decode) so every backend feeds the same decoder
//     and a raw recording of any backend is the same kind of byte stream.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "midimotion/capture/device.h"

namespace midimotion::capture {

// One channel voice message (status 0x80..0xEF). time_s is when its last
// byte arrived, on the capture clock, seconds.
struct MidiMessage {
  double time_s = 0.0;
  std::uint8_t status = 0;  // 0x80..0xEF: kind in the high nibble, channel 0..15 in the low one
  std::uint8_t data1 = 0;   // 0..127 (pitch, controller, program, ...)
  std::uint8_t data2 = 0;   // 0..127 (velocity, value; 0 for one-data-byte messages)
  int kind() const { return status & 0xF0; }
  int channel() const { return status & 0x0F; }
  bool is_note_on() const { return kind() == 0x90 && data2 > 0; }
  bool is_note_off() const { return kind() == 0x80 || (kind() == 0x90 && data2 == 0); }
};

// What the byte decoder carries from one chunk to the next, and what it set
// aside. A stream may be cut anywhere: a message split over chunks is
// completed by the next one.
struct MidiParserState {
  std::uint8_t running = 0;      // running status (0: none)
  std::uint8_t data[2] = {0, 0};
  int have = 0;                  // data bytes of the current message so far
  int skip = 0;                  // data bytes of a system common message still to skip
  bool in_sysex = false;
  std::uint64_t realtime = 0;       // 0xF8..0xFF bytes (clock, start, active sensing...), ignored
  std::uint64_t sysex_messages = 0; // 0xF0 messages skipped
  std::uint64_t system_common = 0;  // 0xF1..0xF6 messages skipped
  std::uint64_t stray_bytes = 0;    // data bytes without a status to belong to
};

// Appends the complete channel messages in bytes[0, n) to `out`, stamped
// time_s. Rules (MIDI 1.0): realtime bytes may sit anywhere, even inside a
// message, and change nothing; running status repeats the last channel
// status; a sysex (F0 .. F7) or system common message cancels running
// status and its bytes are skipped; any status byte ends an unterminated
// sysex. Pure: everything it keeps is in `state`.
void decode_midi_bytes(MidiParserState& state, const std::uint8_t* bytes, std::size_t n, double time_s,
                       std::vector<MidiMessage>& out);

// The bytes of one message as a device sends it without running status.
std::vector<std::uint8_t> encode_midi_message(const MidiMessage& m);

// ---- the fake keyboard

// A scripted stream sent as a keyboard would: message i is sent at
// script[i].time_s seconds after start() and arrives up to jitter_s later
// (uniform, seeded; arrival order is kept). With running_status, a status
// byte equal to the previous one is left out. Every 4th message carries a
// timing clock byte (0xF8) after its status byte and every 7th is split over
// two chunks, as USB MIDI and serial links deliver them; a sysex (an identity
// reply) is sent first. The device vanishes at disconnect_at_s (< 0: never)
// and ends (kEnded) after the last message, or at duration_s when that is
// later.
struct FakeMidiOptions {
  std::vector<MidiMessage> script;  // times in seconds from start, non-decreasing
  double jitter_s = 0.0;            // 0..1 s
  std::uint64_t seed = 1;
  bool running_status = true;
  bool interleave_realtime = true;  // clock bytes inside messages and split chunks (see above)
  bool send_sysex = true;
  double disconnect_at_s = -1.0;
  double duration_s = 0.0;
  bool realtime = true;  // wait for each arrival on the clock (false: as fast as read)
  void validate() const;
};

// A short performance for tests and demos: a melody of `notes` notes every
// `step_s` seconds from t = start_s (pitches rising and falling around middle
// C, velocities 40..100, each held 0.8 of a step, sustain pedal down over the
// second half, a pitch bend wiggle), on channel `channel`.
std::vector<MidiMessage> fake_midi_script(int notes = 16, double step_s = 0.25, double start_s = 0.5,
                                          int channel = 0);

// The arrival time of each scripted message after start (what the device
// will stamp, minus its start time), for checking recordings.
std::vector<double> fake_midi_arrivals(const FakeMidiOptions& options);

std::unique_ptr<Device> make_fake_midi_device(const FakeMidiOptions& options, std::shared_ptr<Clock> clock);

// ---- replay of a raw MIDI recording (device_kind "midi")

// Plays the chunks back at `speed` (0 = as fast as read), stamped on the
// clock (or with their recorded times when keep_times); a "disconnected"
// event in the recording is replayed as a disconnection.
std::unique_ptr<Device> make_midi_replay_device(io::RawRecording recording, const ReplayOptions& options,
                                                std::shared_ptr<Clock> clock, std::string path = {});

// ---- ALSA sequencer

// True when this build has the ALSA backend (libasound2).
bool alsa_midi_available();

// Input ports of the ALSA sequencer that can be read (DeviceInfo::path is
// "client:port", name "client name: port name"). Never throws; `message`
// says what was found, or why nothing was (no sequencer, no permission, a
// build without ALSA).
Enumeration enumerate_midi_inputs();

// Opens the sequencer and subscribes to `port` ("client:port" as listed, or a
// client or port name; empty = the first readable port). Throws
// Error(kDevice) saying what to check when there is no sequencer
// (/dev/snd/seq: the snd-seq kernel module), no such port, or the build has
// no ALSA (kUnsupported).
std::unique_ptr<Device> open_alsa_midi(const std::string& port, std::shared_ptr<Clock> clock);

// Messages from four parallel columns (times in seconds; status 0x80..0xEF,
// data bytes 0..127), as callers outside C++ hand them over. Throws
// Error(kInvalidArgument): field "messages" when the lengths differ,
// "messages[i]" for the first message out of range.
std::vector<MidiMessage> midi_messages_from_columns(const std::vector<double>& time_s, const std::vector<int>& status,
                                                    const std::vector<int>& data1, const std::vector<int>& data2);

}  // namespace midimotion::capture
