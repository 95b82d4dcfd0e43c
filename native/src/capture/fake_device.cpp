// The fake performer and the replay of raw recordings: devices without hardware.
#include <algorithm>
#include <cmath>
#include <set>

#include "midimotion/capture/device.h"
#include "midimotion/core/limits.h"
#include "midimotion/core/math.h"
#include "internal.h"

namespace midimotion::capture {

namespace {

using internal::invalid;

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

class FakeDevice : public internal::ClockedDevice {
 public:
  FakeDevice(FakeOptions o, std::shared_ptr<Clock> clock) : ClockedDevice(std::move(clock)), o_(std::move(o)) {
    o_.validate();
    skip_.insert(o_.skip_frames.begin(), o_.skip_frames.end());
    dup_.insert(o_.duplicate_frames.begin(), o_.duplicate_frames.end());
    info_.kind = o_.layout;
    info_.backend = "fake";
    info_.name = "Fake performer (" + o_.layout + " records at " + std::to_string(int(o_.rate_hz)) + " Hz)";
    info_.nominal_rate_hz = o_.rate_hz;
    info_.sensors = 2;
    info_.has_sequence = o_.layout == "hydra";
  }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    if (not_started("the fake device")) return ReadStatus::kDisconnected;
    const double period = 1.0 / o_.rate_hz;
    int emitted = 0;
    while (emitted < 64) {
      const double t = frame_ * period;  // seconds since start
      if (o_.disconnect_at_s >= 0 && t >= o_.disconnect_at_s) {
        message_ = "the fake device disconnected at " + std::to_string(o_.disconnect_at_s) + " s";
        return ReadStatus::kDisconnected;
      }
      if (o_.duration_s > 0 && t >= o_.duration_s) {
        if (!pending_.empty()) {  // the serial tail still in the "wire"
          out.push_back({clock_->now(), io::RawChunk::kBytes, pending_});
          pending_.clear();
          return ReadStatus::kOk;
        }
        return emitted > 0 ? ReadStatus::kOk : ReadStatus::kEnded;
      }
      double stamp = start_ + t;
      if (o_.realtime) {
        const double now = clock_->now();
        if (start_ + t > now) {
          if (emitted > 0) break;
          if (start_ + t > now + timeout_s) {
            clock_->sleep_until(now + timeout_s);
            return ReadStatus::kOk;
          }
          clock_->sleep_until(start_ + t);
        }
        stamp = clock_->now();
      }
      if (!skip_.count(frame_)) {
        emit(frame_, t, stamp, out);
        if (dup_.count(frame_)) emit(frame_, t, stamp, out);
      }
      ++frame_;
      ++emitted;
      if (!o_.realtime) break;
    }
    return ReadStatus::kOk;
  }

 private:
  void rewind() override { frame_ = 0; }

  void emit(std::int64_t frame, double t, double stamp, std::vector<io::RawChunk>& out) {
    const SensorState l = fake_truth(o_, 0, t), r = fake_truth(o_, 1, t);
    std::vector<std::uint8_t> bytes;
    if (o_.layout == "hydra") {
      bytes = encode_hydra_report(static_cast<std::uint8_t>(frame & 0xff), l, r);
      out.push_back({stamp, io::RawChunk::kBytes, std::move(bytes)});
      return;
    }
    for (int s = 0; s < 2; ++s) {
      const auto rec = o_.layout == "isotrak2" ? encode_isotrak_record(s + 1, ' ', s ? r : l)
                                               : encode_fastrak_record(s + 1, ' ', s ? r : l);
      bytes.insert(bytes.end(), rec.begin(), rec.end());
    }
    const std::size_t piece = o_.chunk_bytes ? o_.chunk_bytes : bytes.size() / 2;
    // Carry-over so pieces straddle records the way a serial port delivers them.
    pending_.insert(pending_.end(), bytes.begin(), bytes.end());
    while (pending_.size() >= piece) {
      out.push_back({stamp, io::RawChunk::kBytes,
                     std::vector<std::uint8_t>(pending_.begin(), pending_.begin() + piece)});
      pending_.erase(pending_.begin(), pending_.begin() + piece);
    }
  }

  FakeOptions o_;
  std::set<std::int64_t> skip_, dup_;
  std::vector<std::uint8_t> pending_;
  std::int64_t frame_ = 0;
};

class ReplayDevice : public internal::RecordingPlayer {
 public:
  ReplayDevice(io::RawRecording rec, ReplayOptions o, std::shared_ptr<Clock> clock, std::string path)
      : RecordingPlayer(std::move(rec), o, std::move(clock)) {
    if (!(o_.speed >= 0) || !std::isfinite(o_.speed)) throw invalid("speed", "must be a finite number >= 0");
    // Validates the layout now rather than at the first read.
    (void)capture::make_decoder(rec_.device_kind);
    info_.kind = rec_.device_kind;
    info_.backend = "replay";
    info_.path = std::move(path);
    info_.name = "Replay of " + (rec_.device_name.empty() ? rec_.device_kind : rec_.device_name);
    info_.nominal_rate_hz = rec_.nominal_rate_hz;
    info_.sensors = rec_.sensors;
    info_.has_sequence = rec_.device_kind == "hydra";
  }
  const io::RawRecording& recording() const { return rec_; }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    if (not_started("the replay")) return ReadStatus::kDisconnected;
    if (next_ >= rec_.chunks.size()) return ReadStatus::kEnded;
    const double t0 = rec_.chunks.front().time_s;
    int emitted = 0;
    while (next_ < rec_.chunks.size() && emitted < 64) {
      const io::RawChunk& c = rec_.chunks[next_];
      const double due = o_.keep_times ? c.time_s
                         : o_.speed > 0 ? start_ + (c.time_s - t0) / o_.speed
                                        : clock_->now();
      const double now = clock_->now();
      if (o_.speed > 0 && due > now) {
        if (emitted > 0) break;
        if (due > now + timeout_s) {
          clock_->sleep_until(now + timeout_s);
          return ReadStatus::kOk;
        }
        clock_->sleep_until(due);
      }
      std::string disconnection;
      if (internal::is_disconnection(c, disconnection)) {
        if (emitted > 0) break;  // deliver the data first, the disconnection next read
        ++next_;
        message_ = std::move(disconnection);
        return ReadStatus::kDisconnected;
      }
      if (c.kind == io::RawChunk::kEvent) {
        ++next_;
        continue;
      }
      ++next_;
      ++emitted;
      io::RawChunk copy = c;
      copy.time_s = o_.keep_times ? c.time_s : clock_->now();
      out.push_back(std::move(copy));
      if (o_.speed == 0) break;
    }
    return ReadStatus::kOk;
  }

};

}  // namespace

void FakeOptions::validate() const {
  if (layout != "hydra" && layout != "isotrak2" && layout != "fastrak")
    throw invalid("layout", "must be hydra, isotrak2 or fastrak, not '" + layout + "'");
  {
    core::Location where;
    where.field = "rate_hz";
    core::check_frame_rate(rate_hz, core::ErrorKind::kInvalidArgument, where);
    where.field = "duration_s";
    core::check_duration(duration_s, core::ErrorKind::kInvalidArgument, where);
  }
  if (!(shoulders_s >= 0) || !(rest_s >= 0)) throw invalid("shoulders_s", "script times must be >= 0");
  if (chunk_bytes > 4096) throw invalid("chunk_bytes", "must be 0..4096");
}

SensorState fake_truth(const FakeOptions& o, int sensor, double t) {
  // Body frame (x left, y up, z forward) -> the fake's tracker frame: the
  // performer faces the base, so tracker = (-x, y + 0.5, 1.0 - z).
  const double side = sensor == 0 ? 1.0 : -1.0;  // left hand on the +x body side
  const core::Vec3 shoulder(0.2 * side, 0.0, 0.0);
  core::Vec3 body;
  const double dance = o.shoulders_s + o.rest_s;
  if (t < o.shoulders_s) {
    body = shoulder;
  } else {
    const core::Vec3 rest = shoulder + core::Vec3(0, -0.6, 0);
    const double u = t - dance;
    const double ph = sensor == 0 ? 0.0 : 1.3;
    const core::Vec3 moving(0.2 * side + 0.15 * side * std::sin(2 * core::kPi * 0.5 * u + ph),
                            -0.2 + 0.25 * std::sin(2 * core::kPi * 0.7 * u + ph),
                            0.35 + 0.1 * std::cos(2 * core::kPi * 0.3 * u + ph));
    const double w = t < dance ? 0.0 : smoothstep(u / 0.5);
    body = (1 - w) * rest + w * moving;
  }
  SensorState s;
  s.position = core::Vec3(-body.x(), body.y() + 0.5, 1.0 - body.z());
  const double a = 0.3 * std::sin(t + sensor);
  s.quat_wxyz = Eigen::Vector4d(std::cos(a / 2), 0, std::sin(a / 2), 0);
  return s;
}

std::unique_ptr<Device> make_fake_device(const FakeOptions& options, std::shared_ptr<Clock> clock) {
  return std::make_unique<FakeDevice>(options, clock ? std::move(clock) : steady_clock());
}

std::unique_ptr<Device> make_replay_device(io::RawRecording recording, const ReplayOptions& options,
                                           std::shared_ptr<Clock> clock, std::string path) {
  return std::make_unique<ReplayDevice>(std::move(recording), options,
                                        clock ? std::move(clock) : steady_clock(), std::move(path));
}

core::RowMatrix fake_truth_positions(const FakeOptions& options, int sensor, const std::vector<double>& times_s) {
  core::RowMatrix out(static_cast<Eigen::Index>(times_s.size()), 3);
  for (std::size_t i = 0; i < times_s.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = fake_truth(options, sensor, times_s[i]).position.transpose();
  return out;
}

}  // namespace midimotion::capture
