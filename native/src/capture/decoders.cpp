#include "midimotion/capture/decoders.h"

#include "midimotion/core/limits.h"

#include <cmath>
#include <cstring>
#include <sstream>

namespace midimotion::capture {

namespace {

std::int16_t i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}
void put_i16(std::vector<std::uint8_t>& out, double v) {
  const auto r = core::saturating_round(v, -32768, 32767);
  const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(r));
  out.push_back(static_cast<std::uint8_t>(u & 0xff));
  out.push_back(static_cast<std::uint8_t>(u >> 8));
}
float f32(const std::uint8_t* p) {
  std::uint32_t u = static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                    static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
void put_f32(std::vector<std::uint8_t>& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
}

Eigen::Vector4d normalised(const Eigen::Vector4d& q) {
  const double n = q.norm();
  return n > 0 ? Eigen::Vector4d(q / n) : Eigen::Vector4d(1, 0, 0, 0);
}

std::string hex(std::uint8_t b) {
  static const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[b >> 4] + digits[b & 15];
}

}  // namespace

void Decoder::warn(const std::string& message) {
  if (warnings_.size() < kMaxWarnings) {
    warnings_.push_back({message, {}});
  } else {
    ++suppressed_;
    core::Warning summary{std::to_string(suppressed_) + " further decoder warnings not listed", {}};
    if (warnings_.size() == kMaxWarnings) warnings_.push_back(summary);
    else warnings_.back() = summary;
  }
}

// ---------------------------------------------------------------- Razer Hydra

void HydraDecoder::reset() {
  seen_ = {false, false};
  mirror_ = {1, 1};
  last_ = {core::Vec3::Zero(), core::Vec3::Zero()};
}

void HydraDecoder::feed(const std::uint8_t* data, std::size_t n, double time_s, std::vector<Sample>& out) {
  if (n != kReportSize) {
    ++stats_.bad_reports;
    warn("skipped a Hydra input report of " + std::to_string(n) +
         " bytes (expected 52: is the Razer configuration software holding the device?)");
    return;
  }
  const std::uint8_t counter = data[7];
  for (int c = 0; c < 2; ++c) {
    const std::uint8_t* b = data + 8 + 22 * c;
    Sample s;
    s.time_s = time_s;
    s.sensor = c;
    s.sequence = counter;
    s.position = core::Vec3(i16(b), i16(b + 2), i16(b + 4)) * 0.001;
    s.quat_wxyz = normalised(Eigen::Vector4d(i16(b + 6), i16(b + 8), i16(b + 10), i16(b + 12)) / 32768.0);
    s.buttons = b[14];
    if (fix_hemisphere_) {
      core::Vec3 p = s.position * mirror_[c];
      if (!seen_[c]) {
        // Docked start: controller 0 on the base's -x side, controller 1 on +x.
        const bool wrong_side = (c == 0 && p.x() > 0) || (c == 1 && p.x() < 0);
        if (wrong_side) {
          mirror_[c] = -mirror_[c];
          p = -p;
          ++stats_.hemisphere_flips;
        }
        seen_[c] = true;
      } else if ((-p - last_[c]).squaredNorm() < (p - last_[c]).squaredNorm()) {
        mirror_[c] = -mirror_[c];
        p = -p;
        ++stats_.hemisphere_flips;
      }
      last_[c] = p;
      s.position = p;
    }
    ++stats_.records;
    out.push_back(s);
  }
}

std::string HydraDecoder::save_state() const {
  std::ostringstream out;
  out.precision(17);
  for (int c = 0; c < 2; ++c)
    out << (seen_[c] ? 1 : 0) << ' ' << mirror_[c] << ' ' << last_[c].x() << ' ' << last_[c].y() << ' '
        << last_[c].z() << ' ';
  return out.str();
}

void HydraDecoder::restore_state(const std::string& state) {
  std::istringstream in(state);
  for (int c = 0; c < 2; ++c) {
    int seen = 0, mirror = 1;
    double x = 0, y = 0, z = 0;
    if (!(in >> seen >> mirror >> x >> y >> z)) {
      reset();
      warn("the saved Hydra hemisphere state was unreadable; decoding from a fresh state");
      return;
    }
    seen_[c] = seen != 0;
    mirror_[c] = mirror < 0 ? -1 : 1;
    last_[c] = core::Vec3(x, y, z);
  }
}

std::vector<std::uint8_t> encode_hydra_report(std::uint8_t sequence, const SensorState& left,
                                              const SensorState& right) {
  std::vector<std::uint8_t> out(8, 0);
  out[7] = sequence;
  for (const SensorState* s : {&left, &right}) {
    for (int k = 0; k < 3; ++k) put_i16(out, s->position[k] * 1000.0);
    for (int k = 0; k < 4; ++k) put_i16(out, s->quat_wxyz[k] * 32768.0);
    out.push_back(s->buttons);
    put_i16(out, 0);
    put_i16(out, 0);
    out.push_back(0);
    out.push_back(0);
    out.push_back(0);
  }
  return out;
}

// ------------------------------------------------------- Polhemus Isotrak II

void IsotrakDecoder::reset() {
  buf_.clear();
  times_.clear();
}

void IsotrakDecoder::feed(const std::uint8_t* data, std::size_t n, double time_s, std::vector<Sample>& out) {
  buf_.insert(buf_.end(), data, data + n);
  times_.insert(times_.end(), n, time_s);
  std::size_t pos = 0;
  auto discard_to = [&](std::size_t to, const char* why) {
    if (to > pos) {
      stats_.bytes_discarded += to - pos;
      ++stats_.resyncs;
      warn(std::string("Isotrak II stream: skipped ") + std::to_string(to - pos) + " bytes (" + why + ")");
    }
    pos = to;
  };
  while (true) {
    std::size_t start = pos;
    while (start < buf_.size() && !(buf_[start] & 0x80)) ++start;
    discard_to(start, "no sync bit");
    if (buf_.size() - pos < kRecordSize) break;
    const std::uint8_t* r = buf_.data() + pos;
    std::size_t bad = 0;
    for (std::size_t i = 1; i < kRecordSize && !bad; ++i)
      if (r[i] & 0x80) bad = i;
    if (bad) {  // a new record starts inside this one: the earlier one lost bytes
      discard_to(pos + bad, "record cut short");
      continue;
    }
    std::uint8_t d[17];
    std::size_t k = 0;
    for (std::size_t g = 0; g < kRecordSize; g += 8) {
      const std::size_t count = (kRecordSize - g >= 8) ? 7 : kRecordSize - g - 1;
      const std::uint8_t high = r[g + count];
      for (std::size_t j = 0; j < count; ++j) {
        std::uint8_t v = r[g + j];
        if (g + j == 0) v &= 0x7f;  // the sync bit is not data
        if (high & (1u << j)) v |= 0x80;
        d[k++] = v;
      }
    }
    if (d[0] != '0' || d[1] < '1' || d[1] > '2') {
      discard_to(pos + 1, "not a '0' record of station 1 or 2");
      continue;
    }
    Sample s;
    s.time_s = times_[pos];
    s.sensor = d[1] - '1';
    const std::uint8_t status = d[2];
    if (status == '@') s.buttons = 1;
    if (status != ' ' && status != '@') {
      s.status = status;
      ++stats_.status_records;
      warn("Isotrak II station " + std::to_string(s.sensor + 1) + " reported status " + hex(status));
    }
    s.position = core::Vec3(i16(d + 3), i16(d + 5), i16(d + 7)) * kPositionScale;
    s.quat_wxyz = normalised(Eigen::Vector4d(i16(d + 9), i16(d + 11), i16(d + 13), i16(d + 15)) / 32767.0);
    ++stats_.records;
    out.push_back(s);
    pos += kRecordSize;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
  times_.erase(times_.begin(), times_.begin() + static_cast<std::ptrdiff_t>(pos));
}

std::vector<std::uint8_t> encode_isotrak_record(int station, char status, const SensorState& s) {
  std::vector<std::uint8_t> d = {'0', static_cast<std::uint8_t>('0' + station),
                                 static_cast<std::uint8_t>(status)};
  for (int k = 0; k < 3; ++k) put_i16(d, s.position[k] / IsotrakDecoder::kPositionScale);
  for (int k = 0; k < 4; ++k) put_i16(d, s.quat_wxyz[k] * 32767.0);
  std::vector<std::uint8_t> out;
  std::size_t k = 0;
  while (k < d.size()) {
    const std::size_t count = std::min<std::size_t>(7, d.size() - k);
    std::uint8_t high = 0;
    for (std::size_t j = 0; j < count; ++j) {
      if (d[k + j] & 0x80) high |= static_cast<std::uint8_t>(1u << j);
      out.push_back(d[k + j] & 0x7f);
    }
    out.push_back(high);
    k += count;
  }
  out[0] |= 0x80;
  return out;
}

// ---------------------------------------------------------- Polhemus Fastrak

void FastrakDecoder::reset() {
  buf_.clear();
  times_.clear();
}

void FastrakDecoder::feed(const std::uint8_t* data, std::size_t n, double time_s, std::vector<Sample>& out) {
  buf_.insert(buf_.end(), data, data + n);
  times_.insert(times_.end(), n, time_s);
  std::size_t pos = 0;
  std::size_t skipped_from = 0, skipped = 0;
  auto flush_skip = [&]() {
    if (skipped) {
      stats_.bytes_discarded += skipped;
      ++stats_.resyncs;
      warn("Fastrak stream: skipped " + std::to_string(skipped) + " bytes at a lost record boundary");
    }
    skipped = 0;
  };
  (void)skipped_from;
  while (buf_.size() - pos >= 2) {
    const std::uint8_t* r = buf_.data() + pos;
    if (r[0] != '0' || r[1] < '1' || r[1] > '4') {
      ++pos;
      ++skipped;
      continue;
    }
    if (buf_.size() - pos < kRecordSize) break;
    float v[7];
    for (int k = 0; k < 7; ++k) v[k] = f32(r + 3 + 4 * k);
    bool plausible = true;
    for (float x : v) plausible = plausible && std::isfinite(x);
    const double qn = plausible ? std::sqrt(double(v[3]) * v[3] + double(v[4]) * v[4] +
                                            double(v[5]) * v[5] + double(v[6]) * v[6])
                                : 0.0;
    plausible = plausible && std::fabs(qn - 1.0) < 0.05;
    for (int k = 0; k < 3 && plausible; ++k) plausible = std::fabs(v[k]) < 1000.0f;  // cm
    if (!plausible) {
      ++pos;
      ++skipped;
      continue;
    }
    flush_skip();
    Sample s;
    s.time_s = times_[pos];
    s.sensor = r[1] - '1';
    const std::uint8_t status = r[2];
    if (status != ' ') {
      s.status = status;
      ++stats_.status_records;
      warn("Fastrak station " + std::to_string(s.sensor + 1) + " reported status '" +
           std::string(1, static_cast<char>(status)) + "' (" + hex(status) + ")");
    }
    s.position = core::Vec3(v[0], v[1], v[2]) * 0.01;
    s.quat_wxyz = normalised(Eigen::Vector4d(v[3], v[4], v[5], v[6]));
    ++stats_.records;
    out.push_back(s);
    pos += kRecordSize;
  }
  flush_skip();
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
  times_.erase(times_.begin(), times_.begin() + static_cast<std::ptrdiff_t>(pos));
}

std::vector<std::uint8_t> encode_fastrak_record(int station, char status, const SensorState& s) {
  std::vector<std::uint8_t> out = {'0', static_cast<std::uint8_t>('0' + station),
                                   static_cast<std::uint8_t>(status)};
  for (int k = 0; k < 3; ++k) put_f32(out, s.position[k] * 100.0);
  for (int k = 0; k < 4; ++k) put_f32(out, s.quat_wxyz[k]);
  return out;
}

std::unique_ptr<Decoder> make_decoder(const std::string& kind) {
  if (kind == "hydra") return std::make_unique<HydraDecoder>();
  if (kind == "isotrak2") return std::make_unique<IsotrakDecoder>();
  if (kind == "fastrak") return std::make_unique<FastrakDecoder>();
  core::Location where;
  where.field = "kind";
  throw core::Error(core::ErrorKind::kInvalidArgument,
                    "unknown record layout '" + kind + "' (expected hydra, isotrak2 or fastrak)", where);
}

}  // namespace midimotion::capture
