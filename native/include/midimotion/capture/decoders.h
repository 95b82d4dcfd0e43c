// Decoders from the bytes a tracker sends to timestamped sensor samples.
//
// Each decoder is a pure function of the bytes it is fed (plus its own state,
// for records split across reads and for resynchronising after garbage): no
// device, no clock, so tests drive them with byte streams built from the
// documented layouts. Layouts (all multi-byte values little-endian):
//
// Razer Hydra (Sixense), one 52-byte HID input report per read:
//   byte 7        8-bit report counter (wraps at 256; a gap means lost reports)
//   bytes 8..29   controller 0 ("left" by the base's docking convention)
//   bytes 30..51  controller 1 ("right")
//   each controller block: int16 x, y, z in millimetres; int16 quaternion
//   w, x, y, z scaled by 1/32768; uint8 buttons; int16 joystick x, y; uint8
//   trigger; 2 unused bytes.
//   The base cannot tell the two hemispheres around it apart: a controller
//   crossing to the other side may be reported mirrored through the base
//   (p -> -p). The decoder keeps each controller continuous: on its first
//   report controller 0 must have x <= 0 and controller 1 x >= 0 (both start
//   docked on their side of the base), and afterwards a report is mirrored
//   whenever its mirror image is closer to the previous position than the
//   report itself.
//
// Polhemus Isotrak II, binary mode ('f'), output list position + quaternion,
// 20 bytes per record: bytes are sent in groups of 8 (7 data bytes + 1 byte
// holding their high bits, bit j for data byte j); the last group has 3 data
// bytes + 1. Only the first byte of a record has bit 7 set on the wire (the
// sync bit); it is masked off before decoding. The 17 decoded bytes are:
// '0' (record type), station '1' or '2', status (' ' good, '@' stylus button
// down, anything else a device warning), then int16 x, y, z (full scale
// +-32767 = +-166.32 cm in metric mode) and int16 quaternion w, x, y, z
// (scaled by 1/32767).
//
// Polhemus Fastrak, binary mode, output list 2,11 (position, quaternion) per
// station, 31 bytes per record: '0', station '1'..'4', status (' ' good,
// anything else a device error or warning letter), then seven float32:
// x, y, z in centimetres (metric mode 'u'), quaternion w, x, y, z. The
// format has no sync bit: the decoder resynchronises on '0' + a station digit
// followed by finite values and a unit quaternion.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/types.h"

namespace midimotion::capture {

// One record of one sensor.
struct Sample {
  double time_s = 0.0;  // host monotonic time the record's first byte arrived, seconds
  int sensor = 0;       // 0-based sensor (Hydra controller, Polhemus station - 1)
  core::Vec3 position = core::Vec3::Zero();  // tracker frame, metres
  Eigen::Vector4d quat_wxyz = Eigen::Vector4d(1, 0, 0, 0);  // unit quaternion, tracker frame
  std::int64_t sequence = -1;  // device counter as sent (Hydra: 0..255), -1 if none
  std::uint8_t status = 0;     // device status character; 0 when the record is clean
  std::uint8_t buttons = 0;    // button bits (Hydra) or 1 = stylus down (Polhemus)
};

struct DecoderStats {
  std::uint64_t records = 0;          // samples produced (a Hydra report gives two)
  std::uint64_t bytes_discarded = 0;  // bytes skipped while looking for a record start
  std::uint64_t resyncs = 0;          // times the decoder lost and found the record boundary
  std::uint64_t bad_reports = 0;      // HID reports of the wrong size, skipped
  std::uint64_t status_records = 0;   // records whose status was not clean
  std::uint64_t hemisphere_flips = 0; // Hydra reports mirrored back to the tracked hemisphere
};

class Decoder {
 public:
  virtual ~Decoder() = default;
  // Decodes n bytes that arrived at time_s (one HID report, or any piece of a
  // serial stream) and appends each complete record to `out`.
  virtual void feed(const std::uint8_t* data, std::size_t n, double time_s,
                    std::vector<Sample>& out) = 0;
  // Forgets partial records and per-sensor state (after a reconnection).
  virtual void reset() = 0;
  virtual const char* kind() const = 0;
  // Records per second per sensor the device sends with `sensors` sensors.
  virtual double nominal_rate_hz(int sensors) const = 0;
  virtual bool has_sequence() const { return false; }
  // State that outlives a record (the Hydra's hemisphere tracking) as text,
  // saved with a raw recording that starts mid-stream so a replay decodes
  // exactly as live did; empty when there is none.
  virtual std::string save_state() const { return {}; }
  virtual void restore_state(const std::string&) {}

  const DecoderStats& stats() const { return stats_; }
  // Warnings collected so far (at most kMaxWarnings, then one summary line).
  const core::Warnings& warnings() const { return warnings_; }

  static constexpr std::size_t kMaxWarnings = 20;

 protected:
  void warn(const std::string& message);
  DecoderStats stats_;
  core::Warnings warnings_;
  std::uint64_t suppressed_ = 0;
};

class HydraDecoder : public Decoder {
 public:
  static constexpr std::size_t kReportSize = 52;
  explicit HydraDecoder(bool fix_hemisphere = true) : fix_hemisphere_(fix_hemisphere) {}
  void feed(const std::uint8_t* data, std::size_t n, double time_s, std::vector<Sample>& out) override;
  void reset() override;
  const char* kind() const override { return "hydra"; }
  double nominal_rate_hz(int) const override { return 250.0; }
  bool has_sequence() const override { return true; }
  std::string save_state() const override;
  void restore_state(const std::string& state) override;

 private:
  bool fix_hemisphere_;
  std::array<bool, 2> seen_{{false, false}};
  std::array<core::Vec3, 2> last_{{core::Vec3::Zero(), core::Vec3::Zero()}};
  std::array<int, 2> mirror_{{1, 1}};
};

class IsotrakDecoder : public Decoder {
 public:
  static constexpr std::size_t kRecordSize = 20;
  static constexpr double kPositionScale = 1.6632 / 32767.0;  // metres per count (metric mode)
  void feed(const std::uint8_t* data, std::size_t n, double time_s, std::vector<Sample>& out) override;
  void reset() override;
  const char* kind() const override { return "isotrak2"; }
  // 60 records per second shared between the active receivers.
  double nominal_rate_hz(int sensors) const override { return 60.0 / (sensors > 0 ? sensors : 1); }

 private:
  std::vector<std::uint8_t> buf_;
  std::vector<double> times_;
};

class FastrakDecoder : public Decoder {
 public:
  static constexpr std::size_t kRecordSize = 31;
  void feed(const std::uint8_t* data, std::size_t n, double time_s, std::vector<Sample>& out) override;
  void reset() override;
  const char* kind() const override { return "fastrak"; }
  // 120 records per second shared between the active stations.
  double nominal_rate_hz(int sensors) const override { return 120.0 / (sensors > 0 ? sensors : 1); }

 private:
  std::vector<std::uint8_t> buf_;
  std::vector<double> times_;
};

// "hydra", "isotrak2" or "fastrak"; throws InvalidArgument naming the kinds.
std::unique_ptr<Decoder> make_decoder(const std::string& kind);

// Encoders: the inverse layouts, used by the fake device (and round-trip
// tests). Positions in metres, quaternions (w, x, y, z).
struct SensorState {
  core::Vec3 position = core::Vec3::Zero();
  Eigen::Vector4d quat_wxyz = Eigen::Vector4d(1, 0, 0, 0);
  std::uint8_t buttons = 0;
};
std::vector<std::uint8_t> encode_hydra_report(std::uint8_t sequence, const SensorState& left,
                                              const SensorState& right);
std::vector<std::uint8_t> encode_isotrak_record(int station, char status, const SensorState& s);
std::vector<std::uint8_t> encode_fastrak_record(int station, char status, const SensorState& s);

}  // namespace midimotion::capture
