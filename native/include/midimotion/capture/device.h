// Capture devices: one interface, several backends.
//
// A Device delivers raw bytes (io::RawChunk, stamped on the capture clock as
// they arrive); a Decoder made from its info().kind turns them into samples.
// Keeping the bytes is what makes raw recordings possible: the recorder saves
// every chunk, and a ReplayDevice plays a saved recording back as if live.
//
// Backends:
//   "hydra"    Razer Hydra over hidapi (vendor 0x1532, product 0x0300)
//   "isotrak2" Polhemus Isotrak II on a serial port (POSIX termios)
//   "fastrak"  Polhemus Fastrak on a serial port (POSIX termios)
//   "fake"     a synthetic performer encoded in any of the layouts above
//   "replay"   a raw recording played back
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "midimotion/capture/clock.h"
#include "midimotion/capture/decoders.h"
#include "midimotion/io/raw_recording.h"

namespace midimotion::capture {

struct DeviceInfo {
  std::string kind;      // record layout / decoder: "hydra", "isotrak2", "fastrak"
  std::string backend;   // "hid", "serial", "fake", "replay"
  std::string path;      // hidraw path, tty path, recording path; empty for the fake
  std::string name;      // human-readable
  std::string serial_number;
  double nominal_rate_hz = 0.0;  // records per second per sensor
  int sensors = 2;
  bool has_sequence = false;     // records carry a frame counter
  bool accessible = true;        // this user may open it (enumeration only)
  std::string hint;              // what to do when it is not accessible
};

enum class ReadStatus {
  kOk,            // zero or more chunks were read
  kEnded,         // a finite source (fake with a duration, replay) has no more data
  kDisconnected,  // the device vanished or stopped talking; see message()
};

class Device {
 public:
  virtual ~Device() = default;
  virtual const DeviceInfo& info() const = 0;
  // Handshake and start streaming. Throws Error(kDevice) with what to check.
  virtual void start() = 0;
  // Waits at most timeout_s for bytes and appends what arrived to `out`.
  virtual ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) = 0;
  // Stops streaming; never throws.
  virtual void stop() = 0;
  // Why the last read returned kDisconnected.
  virtual std::string message() const { return {}; }
  std::unique_ptr<Decoder> make_decoder() const { return capture::make_decoder(info().kind); }
};

// ---- the fake performer

// A synthetic performer whose two hands move smoothly in front of the body,
// sent in the byte layout of a real device so the whole decode path runs.
// The performer's tracker frame is fixed (fake_truth gives the exact pose).
// Timeline: [0, shoulders_s) hands on the shoulders, [shoulders_s,
// shoulders_s + rest_s) arms hanging at rest, then dancing.
struct FakeOptions {
  std::string layout = "hydra";   // bytes of which device: hydra, isotrak2, fastrak
  double rate_hz = 240.0;         // records per second per sensor; (0, core::kMaxFrameRate]
  double duration_s = 0.0;        // 0 = endless, else kEnded after this long; <= core::kMaxDurationS
  double shoulders_s = 1.0;       // calibration script, see above
  double rest_s = 1.0;
  std::vector<std::int64_t> skip_frames;       // frame indices never sent
  std::vector<std::int64_t> duplicate_frames;  // frame indices sent twice
  double disconnect_at_s = -1.0;  // the device vanishes at this time (< 0: never)
  std::size_t chunk_bytes = 0;    // serial layouts: split the stream into pieces this big (0 = per record)
  bool realtime = true;           // wait for each frame's time on the clock (false: as fast as read)
  void validate() const;
};

// The exact pose of the fake performer's sensor at time t (seconds from the
// fake's start), in its tracker frame. The performer faces the tracker's base:
// their left is tracker -x, up +y, forward -z; the left shoulder is at
// (-0.2, 0.5, 1.0) m, the right at (0.2, 0.5, 1.0) m, arms 0.6 m long.
// Sensor 0 is the left hand.
SensorState fake_truth(const FakeOptions& options, int sensor, double t);

std::unique_ptr<Device> make_fake_device(const FakeOptions& options, std::shared_ptr<Clock> clock);

// ---- replay of a raw recording

struct ReplayOptions {
  double speed = 1.0;        // 1 = as recorded, 2 = twice as fast, 0 = as fast as read
  bool keep_times = false;   // stamp chunks with their recorded times instead of the clock's
};
std::unique_ptr<Device> make_replay_device(io::RawRecording recording, const ReplayOptions& options,
                                           std::shared_ptr<Clock> clock, std::string path = {});

// ---- hardware

struct SerialOptions {
  int baud = 115200;  // the Polhemus units' switches set 9600..115200
  int sensors = 2;    // active stations
};
// Razer Hydra: `path` is the hidraw path of the data interface from
// enumerate_devices(), or empty for the first Hydra found.
std::unique_ptr<Device> open_hydra(const std::string& path, std::shared_ptr<Clock> clock);
// Isotrak II or Fastrak (kind "isotrak2" / "fastrak") on a tty.
std::unique_ptr<Device> open_polhemus(const std::string& kind, const std::string& tty_path,
                                      const SerialOptions& options, std::shared_ptr<Clock> clock);

// What is connected: Hydras (hidapi), serial ports that may hold a Polhemus
// (USB-serial adapters and /dev/serial/by-id), each with whether this user
// may open it and a udev hint when not. Never throws; `message` says what was
// found or why nothing was.
struct Enumeration {
  std::vector<DeviceInfo> devices;
  std::string message;
};
Enumeration enumerate_devices();

bool hidapi_available();

// fake_truth's position at each of `times_s`: one row (x, y, z) per time, metres.
core::RowMatrix fake_truth_positions(const FakeOptions& options, int sensor, const std::vector<double>& times_s);

}  // namespace midimotion::capture
