// Recording takes from a capture device.
//
// The Recorder owns a thread that reads the device (never blocking its
// caller), stamps every chunk on the capture clock, decodes it, checks the
// frame sequence and keeps everything: every sample in the take history and
// every raw byte in a raw recording. The caller (Blender's timer, a test)
// drains new samples with poll() from a bounded lock-free single-producer /
// single-consumer ring; when the caller is too slow, samples that find the
// ring full are left out of the *live view* (counted as live_overruns) but
// the take history never loses one. If the device vanishes the thread stops, the take so far stays,
// and status() says disconnected with a warning. If anything else fails in
// the thread (out of memory, a decoder's error, the take reaching
// options.max_duration_s or core::kMaxFrames samples per sensor), the thread
// catches it, stops, keeps the take so far, and status() says "failed" with
// the reason as its message and a warning.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "midimotion/capture/calibration.h"
#include "midimotion/capture/device.h"
#include "midimotion/core/limits.h"

namespace midimotion::capture {

// Checks one sensor's frame sequence: device counters where records carry
// them (modulo `modulus`), else arrival times against the nominal rate.
// A repeated counter is a duplicate (dropped from the take); a gap of k counts
// is k - 1 lost frames. Without counters, a gap of more than 1.5 periods
// counts the missing periods, minus frames that arrive in a burst afterwards
// (serial ports deliver late records together), and a record identical to
// the previous one arriving within half a period is a duplicate.
class FrameChecker {
 public:
  FrameChecker(double nominal_rate_hz, bool use_sequence, int modulus = 256)
      : rate_(nominal_rate_hz), use_sequence_(use_sequence), modulus_(modulus) {}
  // Returns false when the sample is a duplicate and should be skipped.
  bool accept(const Sample& s);
  std::uint64_t dropped() const { return dropped_ + pending_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t accepted() const { return accepted_; }

 private:
  double rate_;
  bool use_sequence_;
  int modulus_;
  bool have_last_ = false;
  Sample last_;
  std::uint64_t dropped_ = 0, pending_ = 0, duplicates_ = 0, accepted_ = 0;
};

// Decoder + per-sensor frame checks: bytes in, clean samples out. Shared by
// the live recorder and the offline decode of a raw recording, so both give
// the same samples from the same bytes.
class SampleProcessor {
 public:
  SampleProcessor(const std::string& kind, double nominal_rate_hz, int sensors);
  // Appends the accepted samples of one chunk to `out`.
  void process(const io::RawChunk& chunk, std::vector<Sample>& out);
  const Decoder& decoder() const { return *decoder_; }
  Decoder& decoder() { return *decoder_; }
  std::uint64_t dropped() const;
  std::uint64_t duplicates() const;
  std::uint64_t out_of_range_sensor() const { return bad_sensor_; }

 private:
  std::unique_ptr<Decoder> decoder_;
  std::vector<FrameChecker> checkers_;
  std::vector<Sample> scratch_;
  std::uint64_t bad_sensor_ = 0;
};

// A take resampled on a regular grid. Frame 0 is at first_time_s on the
// capture clock; offset_s = music_start_time_s - first_time_s (the take's
// time at which the music starts: music_time = take_time - offset_s).
struct CapturedTake {
  core::Take take;
  double first_time_s = 0.0;
  double offset_s = 0.0;
  core::Warnings warnings;
};

// Builds the take from samples (any order of sensors, times increasing per
// sensor) between begin_s and end_s on the capture clock: positions go to the
// body frame through `calibration` (left hand = calibration.left_sensor) and
// are linearly interpolated at `fps` over the span where both sensors have
// data. Throws InvalidData when a sensor has no samples or the span is empty.
CapturedTake build_take(const std::vector<Sample>& samples, const io::TrackerCalibration& calibration,
                        double fps, double music_start_time_s, double begin_s = -1e300,
                        double end_s = 1e300, const std::string& source = "capture");

// Decodes a whole raw recording offline (the same path as live capture).
std::vector<Sample> decode_raw_recording(const io::RawRecording& rec, core::Warnings* warnings = nullptr);

struct RecorderOptions {
  std::size_t ring_capacity = 1 << 14;  // live-view samples buffered between polls (power of two)
  double read_timeout_s = 0.02;         // how long one device read may wait
  bool keep_raw = true;                 // keep every byte for a raw recording
  double max_duration_s = core::kMaxDurationS;  // history span at which the take stops; (0, kMaxDurationS]
  void validate() const;
};

struct RecorderStatus {
  std::string state = "idle";  // idle, running, stopped, ended, disconnected, failed
  std::uint64_t samples = 0;   // accepted samples in the history (all sensors)
  std::vector<std::uint64_t> samples_per_sensor;
  std::uint64_t dropped = 0;       // records the device lost, summed over sensors (a lost
                                   // Hydra report counts twice: one record per controller)
  std::uint64_t duplicates = 0;    // repeated frames removed
  std::uint64_t live_overruns = 0; // live-view samples the caller did not poll in time
  std::uint64_t raw_bytes = 0;
  double first_time_s = 0.0, last_time_s = 0.0;
  double measured_rate_hz = 0.0;   // accepted samples per second per sensor
  std::string message;             // why it stopped, when it did not stop on request
  core::Warnings warnings;
};

class Recorder {
 public:
  Recorder(std::unique_ptr<Device> device, std::shared_ptr<Clock> clock, RecorderOptions options = {});
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  const DeviceInfo& device_info() const { return info_; }
  // Starts the device and the reading thread. Throws the device's error.
  void start();
  // Stops the thread and the device; the history stays. Safe to call twice.
  void stop();
  bool running() const { return running_.load(); }
  // Moves up to `max` new samples to `out` (non-blocking; single consumer).
  std::size_t poll(std::vector<Sample>& out, std::size_t max = static_cast<std::size_t>(-1));
  RecorderStatus status() const;
  double now() const { return clock_->now(); }
  // Forgets the history (samples, raw bytes, counts) but keeps running: the
  // start of a new take.
  void clear();
  // Forgets the history older than `seconds` before the newest sample (a long
  // live view before a take need not hold hours of samples).
  void forget_older_than(double seconds);

  // Mean position of each sensor over the last `seconds` of the history
  // (tracker frame); throws InvalidData when a sensor has no sample there.
  std::vector<core::Vec3> recent_mean(double seconds) const;
  void set_calibration(const io::TrackerCalibration& c);
  io::TrackerCalibration calibration() const;

  // Copies of the history.
  std::vector<Sample> samples() const;
  io::RawRecording raw_recording() const;
  // The take between begin_s and end_s; with `raw`, also the raw recording
  // copied at the same instant, so that the take replayed from it is the same.
  CapturedTake take(double fps, double music_start_time_s, double begin_s = -1e300,
                    double end_s = 1e300, io::RawRecording* raw = nullptr) const;

 private:
  void run();
  void read_loop();
  void end_run(ReadStatus st, const std::string& why);  // with mutex_ held
  void check_limits() const;                             // with mutex_ held; throws at the size limits
  void fail_run(const char* what) noexcept;
  void push_live(const Sample& s);

  std::unique_ptr<Device> device_;
  std::shared_ptr<Clock> clock_;
  RecorderOptions options_;
  DeviceInfo info_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};

  // live ring (single producer: the thread; single consumer: poll)
  std::vector<Sample> ring_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<std::uint64_t> overruns_{0};

  mutable std::mutex mutex_;  // guards everything below
  std::unique_ptr<SampleProcessor> processor_;
  std::vector<Sample> history_;
  std::vector<std::uint64_t> per_sensor_;  // samples of each sensor in history_
  io::RawRecording raw_;
  std::uint64_t raw_bytes_ = 0;
  std::uint64_t dropped_base_ = 0, duplicates_base_ = 0;
  std::string state_ = "idle";
  std::string message_;
  core::Warnings warnings_;
  io::TrackerCalibration calibration_;
};

}  // namespace midimotion::capture
