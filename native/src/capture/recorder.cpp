#include "midimotion/capture/recorder.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "midimotion/core/limits.h"
#include "internal.h"

namespace midimotion::capture {

namespace {

core::Error invalid_data(const std::string& field, const std::string& msg) {
  return core::field_error(core::ErrorKind::kInvalidData, field, msg);
}

bool same_pose(const Sample& a, const Sample& b) {
  return a.position == b.position && a.quat_wxyz == b.quat_wxyz && a.status == b.status &&
         a.buttons == b.buttons;
}

}  // namespace

// ------------------------------------------------------------ FrameChecker

bool FrameChecker::accept(const Sample& s) {
  if (!have_last_) {
    have_last_ = true;
    last_ = s;
    ++accepted_;
    return true;
  }
  const double dt = s.time_s - last_.time_s;
  if (use_sequence_ && s.sequence >= 0 && last_.sequence >= 0) {
    const std::int64_t d = ((s.sequence - last_.sequence) % modulus_ + modulus_) % modulus_;
    if (d == 0) {
      ++duplicates_;
      return false;
    }
    std::int64_t missing = d - 1;
    // The counter wraps: a silence longer than half its cycle is measured by time.
    if (rate_ > 0 && dt * rate_ > modulus_ / 2.0)
      missing = std::max<std::int64_t>(missing, core::saturating_round(dt * rate_, 1, core::kMaxFrames) - 1);
    dropped_ += static_cast<std::uint64_t>(missing);
  } else if (rate_ > 0) {
    const double periods = dt * rate_;
    if (periods < 0.5 && same_pose(s, last_)) {
      ++duplicates_;
      return false;
    }
    if (periods > 1.5) {
      pending_ += static_cast<std::uint64_t>(core::saturating_round(periods, 1, core::kMaxFrames) - 1);
    } else if (periods < 0.5 && pending_ > 0) {
      --pending_;  // a late record arriving in a burst was not lost
    }
  }
  last_ = s;
  ++accepted_;
  return true;
}

// --------------------------------------------------------- SampleProcessor

SampleProcessor::SampleProcessor(const std::string& kind, double nominal_rate_hz, int sensors)
    : decoder_(make_decoder(kind)) {
  const double rate = nominal_rate_hz > 0 ? nominal_rate_hz : decoder_->nominal_rate_hz(sensors);
  for (int i = 0; i < std::max(1, sensors); ++i) checkers_.emplace_back(rate, decoder_->has_sequence());
}

void SampleProcessor::process(const io::RawChunk& chunk, std::vector<Sample>& out) {
  if (chunk.kind != io::RawChunk::kBytes) return;
  scratch_.clear();
  decoder_->feed(chunk.bytes.data(), chunk.bytes.size(), chunk.time_s, scratch_);
  for (const Sample& s : scratch_) {
    if (s.sensor < 0 || s.sensor >= static_cast<int>(checkers_.size())) {
      ++bad_sensor_;
      continue;
    }
    if (checkers_[s.sensor].accept(s)) out.push_back(s);
  }
}

std::uint64_t SampleProcessor::dropped() const {
  std::uint64_t n = 0;
  for (const auto& c : checkers_) n += c.dropped();
  return n;
}

std::uint64_t SampleProcessor::duplicates() const {
  std::uint64_t n = 0;
  for (const auto& c : checkers_) n += c.duplicates();
  return n;
}

// ---------------------------------------------------------------- takes

CapturedTake build_take(const std::vector<Sample>& samples, const io::TrackerCalibration& cal, double fps,
                        double music_start_time_s, double begin_s, double end_s, const std::string& source) {
  {
    core::Location where;
    where.field = "fps";
    core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  }
  const int left_sensor = cal.valid ? cal.left_sensor : 0;
  std::vector<double> t[2];
  std::vector<core::Vec3> p[2];
  for (const Sample& s : samples) {
    const int hand = s.sensor == left_sensor ? 0 : (s.sensor == 1 - left_sensor ? 1 : -1);
    if (hand < 0) continue;
    if (!t[hand].empty() && s.time_s < t[hand].back()) continue;  // never go back in time
    t[hand].push_back(s.time_s);
    p[hand].push_back(to_body(cal, s.position));
  }
  for (int h = 0; h < 2; ++h)
    if (t[h].empty())
      throw invalid_data(h == 0 ? "left" : "right",
                         std::string("no samples of the ") + (h == 0 ? "left" : "right") +
                             " hand's sensor were recorded");
  const double t0 = std::max({t[0].front(), t[1].front(), begin_s});
  const double t1 = std::min({t[0].back(), t[1].back(), end_s});
  if (!(t1 >= t0)) throw invalid_data("samples", "the two sensors have no time span in common in the take");
  core::Location span_at;
  span_at.path = source;
  span_at.field = "samples";
  const auto n = core::frame_count(t1 - t0, fps, core::ErrorKind::kInvalidData, span_at);
  CapturedTake out;
  out.take.fps = fps;
  out.take.start_s = 0.0;
  out.take.source = source;
  out.first_time_s = t0;
  out.offset_s = music_start_time_s - t0;
  for (int h = 0; h < 2; ++h) {
    core::Positions& dst = h == 0 ? out.take.left : out.take.right;
    dst.resize(n, 3);
    std::size_t j = 0;
    const auto& tt = t[h];
    const auto& pp = p[h];
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tg = t0 + static_cast<double>(i) / fps;
      while (j + 1 < tt.size() && tt[j + 1] <= tg) ++j;
      core::Vec3 v;
      if (j + 1 >= tt.size() || tg <= tt[j]) {
        v = pp[j];
      } else {
        const double u = (tg - tt[j]) / (tt[j + 1] - tt[j]);
        v = (1 - u) * pp[j] + u * pp[j + 1];
      }
      dst.row(i) = v.transpose();
    }
  }
  if (cal.valid) {
    out.take.left_arm_length = cal.left_arm_length;
    out.take.right_arm_length = cal.right_arm_length;
  } else {
    out.warnings.push_back({"the take was not calibrated: positions are in the tracker's frame (not the "
                            "body frame) and the arm lengths are unknown",
                            {}});
  }
  out.take.validate();
  return out;
}

std::vector<Sample> decode_raw_recording(const io::RawRecording& rec, core::Warnings* warnings) {
  rec.validate();
  SampleProcessor proc(rec.device_kind, rec.nominal_rate_hz, rec.sensors);
  const auto state = rec.metadata.find("decoder_state");
  if (state != rec.metadata.end()) proc.decoder().restore_state(state->second);
  std::vector<Sample> out;
  for (const auto& c : rec.chunks) {
    if (c.kind == io::RawChunk::kEvent && warnings)
      warnings->push_back({"recorded event at " + std::to_string(c.time_s) + " s: " +
                               std::string(c.bytes.begin(), c.bytes.end()),
                           {}});
    proc.process(c, out);
  }
  if (warnings) {
    for (const auto& w : proc.decoder().warnings()) warnings->push_back(w);
    if (proc.dropped())
      warnings->push_back({std::to_string(proc.dropped()) + " frames were lost by the device", {}});
  }
  return out;
}

// ---------------------------------------------------------------- Recorder

void RecorderOptions::validate() const {
  core::Location where;
  if (ring_capacity < 2 || (ring_capacity & (ring_capacity - 1)) != 0) {
    where.field = "ring_capacity";
    throw core::Error(core::ErrorKind::kInvalidArgument, "must be a power of two >= 2", where);
  }
  if (!(read_timeout_s > 0 && read_timeout_s <= 1.0)) {
    where.field = "read_timeout_s";
    throw core::Error(core::ErrorKind::kInvalidArgument, "must be in (0, 1] seconds", where);
  }
  if (!(max_duration_s > 0 && max_duration_s <= core::kMaxDurationS)) {
    where.field = "max_duration_s";
    throw core::Error(core::ErrorKind::kInvalidArgument, "must be in (0, 21600] seconds (6 hours)", where);
  }
}

Recorder::Recorder(std::unique_ptr<Device> device, std::shared_ptr<Clock> clock, RecorderOptions options)
    : device_(std::move(device)), clock_(clock ? std::move(clock) : steady_clock()), options_(options) {
  options_.validate();
  if (!device_) {
    core::Location where;
    where.field = "device";
    throw core::Error(core::ErrorKind::kInvalidArgument, "no device given", where);
  }
  info_ = device_->info();
  ring_.resize(options_.ring_capacity);
  per_sensor_.assign(std::max(1, info_.sensors), 0);
  processor_ = std::make_unique<SampleProcessor>(info_.kind, info_.nominal_rate_hz, info_.sensors);
  raw_.device_kind = info_.kind;
  raw_.device_name = info_.name;
  raw_.nominal_rate_hz = info_.nominal_rate_hz;
  raw_.sensors = info_.sensors;
  raw_.clock = "steady";
}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  internal::ReaderThread{thread_, running_, stop_requested_, mutex_, state_, message_}.start(*device_,
                                                                                           [this] { run(); });
}

void Recorder::stop() {
  stop_requested_ = true;
  if (thread_.joinable()) thread_.join();
  if (running_.exchange(false) || true) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ == "running") state_ = "stopped";
  }
  device_->stop();
}

void Recorder::push_live(const Sample& s) {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  const std::size_t tail = tail_.load(std::memory_order_acquire);
  if (head - tail >= ring_.size()) {
    overruns_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ring_[head & (ring_.size() - 1)] = s;
  head_.store(head + 1, std::memory_order_release);
}

std::size_t Recorder::poll(std::vector<Sample>& out, std::size_t max) {
  std::size_t tail = tail_.load(std::memory_order_relaxed);
  const std::size_t head = head_.load(std::memory_order_acquire);
  std::size_t n = 0;
  while (tail != head && n < max) {
    out.push_back(ring_[tail & (ring_.size() - 1)]);
    ++tail;
    ++n;
  }
  tail_.store(tail, std::memory_order_release);
  return n;
}

void Recorder::run() {
  // Whatever fails is handed to the owner through status().
  internal::run_guarded(running_, "an unknown error", [this] { read_loop(); },
                        [this](const char* what) { fail_run(what); });
}

void Recorder::fail_run(const char* what) noexcept {
  try {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = "failed";
    message_ = what;
    warnings_.push_back({"the recording stopped (" + message_ + "); the " + std::to_string(history_.size()) +
                             " samples recorded so far are kept",
                         {}});
  } catch (...) {
    // Out of memory even for the message: the state is what the owner needs.
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      state_ = "failed";
    } catch (...) {
    }
  }
}

void Recorder::check_limits() const {
  core::Location where;
  where.field = "samples";
  const auto sensors = static_cast<std::size_t>(std::max(1, info_.sensors));
  if (history_.size() > static_cast<std::size_t>(core::kMaxFrames) * sensors)
    throw core::Error(core::ErrorKind::kInvalidData,
                      "the take reached the limit of " + std::to_string(core::kMaxFrames) + " samples per sensor",
                      where);
  if (!history_.empty() && history_.back().time_s - history_.front().time_s > options_.max_duration_s) {
    std::ostringstream m;
    m << "the take reached the limit of " << options_.max_duration_s << " s";
    throw core::Error(core::ErrorKind::kInvalidData, m.str(), where);
  }
}

void Recorder::read_loop() {
  std::vector<io::RawChunk> chunks;
  std::vector<Sample> fresh;
  while (!stop_requested_.load()) {
    chunks.clear();
    fresh.clear();
    ReadStatus st;
    std::string why;
    try {
      st = device_->read(options_.read_timeout_s, chunks);
      if (st == ReadStatus::kDisconnected) why = device_->message();
    } catch (const std::exception& e) {
      st = ReadStatus::kDisconnected;
      why = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& c : chunks) {
        processor_->process(c, fresh);
        raw_bytes_ += c.bytes.size();
        if (options_.keep_raw) raw_.chunks.push_back(std::move(c));
      }
      history_.insert(history_.end(), fresh.begin(), fresh.end());
      for (const Sample& x : fresh)
        if (x.sensor >= 0 && x.sensor < static_cast<int>(per_sensor_.size())) ++per_sensor_[x.sensor];
      if (st != ReadStatus::kOk) end_run(st, why);
      check_limits();
    }
    for (const Sample& s : fresh) push_live(s);
    if (st != ReadStatus::kOk) break;
  }
}

void Recorder::end_run(ReadStatus st, const std::string& why) {
  const double t = clock_->now();
  if (st == ReadStatus::kEnded) {
    state_ = "ended";
    message_ = "the source has no more data";
    return;
  }
  state_ = "disconnected";
  message_ = why.empty() ? "the device stopped responding" : why;
  std::ostringstream w;
  w << "the device disconnected " << (history_.empty() ? 0.0 : t - history_.front().time_s)
    << " s into the take (" << message_ << "); the " << history_.size() << " samples recorded so far are kept";
  warnings_.push_back({w.str(), {}});
  if (options_.keep_raw) {
    const std::string text = "disconnected: " + message_;
    const double stamp = raw_.chunks.empty() ? t : std::max(t, raw_.chunks.back().time_s);
    raw_.chunks.push_back({stamp, io::RawChunk::kEvent, {text.begin(), text.end()}});
  }
}

RecorderStatus Recorder::status() const {
  RecorderStatus s;
  std::lock_guard<std::mutex> lock(mutex_);
  s.state = state_;
  s.message = message_;
  s.samples = history_.size();
  s.samples_per_sensor = per_sensor_;
  s.dropped = processor_->dropped() - dropped_base_;
  s.duplicates = processor_->duplicates() - duplicates_base_;
  s.live_overruns = overruns_.load();
  s.raw_bytes = raw_bytes_;
  if (!history_.empty()) {
    s.first_time_s = history_.front().time_s;
    s.last_time_s = history_.back().time_s;
    const double span = s.last_time_s - s.first_time_s;
    if (span > 0 && s.samples_per_sensor[0] > 1)
      s.measured_rate_hz = static_cast<double>(s.samples_per_sensor[0] - 1) / span;
  }
  s.warnings = warnings_;
  for (const auto& w : processor_->decoder().warnings()) s.warnings.push_back(w);
  if (s.dropped)
    s.warnings.push_back({std::to_string(s.dropped) + " frames were lost by the device during the take", {}});
  if (s.duplicates)
    s.warnings.push_back({std::to_string(s.duplicates) + " repeated frames were removed", {}});
  return s;
}

void Recorder::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  history_.clear();
  per_sensor_.assign(per_sensor_.size(), 0);
  raw_.chunks.clear();
  raw_.metadata["decoder_state"] = processor_->decoder().save_state();
  raw_bytes_ = 0;
  dropped_base_ = processor_->dropped();
  duplicates_base_ = processor_->duplicates();
  warnings_.clear();
}

void Recorder::forget_older_than(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (history_.empty()) return;
  const double from = history_.back().time_s - seconds;
  const auto keep = std::lower_bound(history_.begin(), history_.end(), from,
                                     [](const Sample& a, double t) { return a.time_s < t; });
  for (auto it = history_.begin(); it != keep; ++it)
    if (it->sensor >= 0 && it->sensor < static_cast<int>(per_sensor_.size())) --per_sensor_[it->sensor];
  history_.erase(history_.begin(), keep);
  const auto raw_keep = std::lower_bound(raw_.chunks.begin(), raw_.chunks.end(), from,
                                         [](const io::RawChunk& c, double t) { return c.time_s < t; });
  if (raw_keep != raw_.chunks.begin()) {
    // What is left must replay from the decoder's state at its first chunk:
    // run the forgotten chunks through a decoder started where they started.
    auto replay = make_decoder(info_.kind);
    const auto state = raw_.metadata.find("decoder_state");
    if (state != raw_.metadata.end()) replay->restore_state(state->second);
    std::vector<Sample> scratch;
    for (auto it = raw_.chunks.begin(); it != raw_keep; ++it) {
      if (it->kind == io::RawChunk::kBytes) replay->feed(it->bytes.data(), it->bytes.size(), it->time_s, scratch);
      scratch.clear();
    }
    raw_.metadata["decoder_state"] = replay->save_state();
    raw_.chunks.erase(raw_.chunks.begin(), raw_keep);
  }
}

std::vector<core::Vec3> Recorder::recent_mean(double seconds) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const int n = std::max(1, info_.sensors);
  std::vector<core::Vec3> sum(n, core::Vec3::Zero());
  std::vector<int> count(n, 0);
  if (!history_.empty()) {
    const double from = history_.back().time_s - seconds;
    for (auto it = history_.rbegin(); it != history_.rend() && it->time_s >= from; ++it) {
      if (it->sensor < 0 || it->sensor >= n) continue;
      sum[it->sensor] += it->position;
      ++count[it->sensor];
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!count[i])
      throw invalid_data("sensor " + std::to_string(i),
                         "no samples in the last " + std::to_string(seconds) +
                             " s: is the device streaming and the sensor plugged in?");
    sum[i] /= count[i];
  }
  return sum;
}

void Recorder::set_calibration(const io::TrackerCalibration& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  calibration_ = c;
}

io::TrackerCalibration Recorder::calibration() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return calibration_;
}

std::vector<Sample> Recorder::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return history_;
}

io::RawRecording Recorder::raw_recording() const {
  std::lock_guard<std::mutex> lock(mutex_);
  io::RawRecording r = raw_;
  r.calibration = calibration_;
  return r;
}

CapturedTake Recorder::take(double fps, double music_start_time_s, double begin_s, double end_s,
                            io::RawRecording* raw) const {
  std::vector<Sample> copy;
  io::TrackerCalibration cal;
  core::Warnings warnings;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    copy = history_;
    cal = calibration_;
    warnings = warnings_;
    if (raw != nullptr) {
      *raw = raw_;
      raw->calibration = calibration_;
    }
  }
  CapturedTake t = build_take(copy, cal, fps, music_start_time_s, begin_s, end_s, info_.name);
  warnings.insert(warnings.end(), t.warnings.begin(), t.warnings.end());
  t.warnings = std::move(warnings);
  return t;
}

}  // namespace midimotion::capture
