// Raw tracker recordings: every byte a capture device sent, with the host
// time it arrived, so a take can be decoded again later (with a better
// decoder, another calibration) or replayed as if the device were live.
//
// File layout (version 1, all integers and floats little-endian):
//
//   offset  size  field
//   0       8     magic "MMRAWREC"
//   8       4     uint32 format version (1)
//   12      4     uint32 header length H (bytes)
//   16      H     header: one JSON object in UTF-8 (see RawRecording below:
//                 device_kind, device_name, nominal_rate_hz, sensors,
//                 clock, calibration, metadata)
//   16+H    ...   chunks until the end of the file, each:
//                   8  float64 time_s   host monotonic time of arrival, seconds
//                   1  uint8   kind     0 = bytes from the device,
//                                       1 = event (UTF-8 text such as "disconnected")
//                   4  uint32  length n
//                   n  bytes
//
// Times are on the recorder's clock (std::chrono::steady_clock in seconds, or
// a simulated clock in tests); only differences between them mean anything.
// Files are written atomically (temporary file, then rename).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/types.h"

namespace midimotion::io {

// The body frame of a performer measured before a take (SPEC 1.2): a point p
// in the tracker's frame (metres) is  body = rotation * (p - origin),  with
// the origin at the shoulders' midpoint, x to the performer's left, y up and
// z forward.
struct TrackerCalibration {
  bool valid = false;
  core::Mat3 rotation = core::Mat3::Identity();  // body from tracker (orthonormal, det +1)
  core::Vec3 origin = core::Vec3::Zero();        // shoulders' midpoint, tracker frame, metres
  core::Vec3 left_shoulder = core::Vec3::Zero();   // tracker frame, metres
  core::Vec3 right_shoulder = core::Vec3::Zero();  // tracker frame, metres
  double left_arm_length = 0.0;   // shoulder to hand, metres (0 = unknown)
  double right_arm_length = 0.0;  // shoulder to hand, metres (0 = unknown)
  int left_sensor = 0;            // which sensor the left hand holds (the other is the right)
};

struct RawChunk {
  enum Kind : std::uint8_t { kBytes = 0, kEvent = 1 };
  double time_s = 0.0;
  std::uint8_t kind = kBytes;
  std::vector<std::uint8_t> bytes;
};

struct RawRecording {
  std::string device_kind;     // "hydra", "isotrak2", "fastrak" (decoder to use)
  std::string device_name;     // human-readable, e.g. "Razer Hydra (fake)"
  double nominal_rate_hz = 0;  // records per second per sensor the device promises
  int sensors = 2;
  std::string clock = "steady";  // what the chunk times are measured on
  TrackerCalibration calibration;
  std::map<std::string, std::string> metadata;  // free text: music_start_s, notes...
  std::vector<RawChunk> chunks;

  // Throws InvalidData naming the field (empty kind, non-increasing times...).
  void validate() const;
};

// Serialised bytes of a recording (the file layout above).
std::vector<std::uint8_t> serialise_raw_recording(const RawRecording& rec);
// Parses bytes; `name` is used in error locations. Throws NotFormat on a wrong
// magic, Corrupt with the byte offset on a truncated chunk or a bad header,
// Unsupported on a newer version.
RawRecording parse_raw_recording(const std::uint8_t* data, std::size_t size,
                                 const std::string& name = "<memory>");
// Writes atomically (temporary file beside `path`, then rename); throws Io.
void write_raw_recording(const RawRecording& rec, const std::string& path);
RawRecording read_raw_recording(const std::string& path);

}  // namespace midimotion::io
