#include "midimotion/io/raw_recording.h"
#include "midimotion/core/file_io.h"
#include "midimotion/core/limits.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>

namespace midimotion::io {

namespace {

constexpr char kMagic[8] = {'M', 'M', 'R', 'A', 'W', 'R', 'E', 'C'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kChunkHead = 8 + 1 + 4;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_f64(std::vector<std::uint8_t>& out, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
double get_f64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

core::Error fail(core::ErrorKind kind, const std::string& name, std::int64_t offset,
                 const std::string& field, const std::string& msg) {
  core::Location where;
  where.path = name;
  where.byte_offset = offset;
  where.field = field;
  return core::Error(kind, msg, where);
}

nlohmann::json vec_json(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json header_json(const RawRecording& rec) {
  nlohmann::json h;
  h["device_kind"] = rec.device_kind;
  h["device_name"] = rec.device_name;
  h["nominal_rate_hz"] = rec.nominal_rate_hz;
  h["sensors"] = rec.sensors;
  h["clock"] = rec.clock;
  const auto& c = rec.calibration;
  if (c.valid) {
    nlohmann::json cj;
    nlohmann::json rot = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) rot.push_back(c.rotation(r, k));
    cj["rotation"] = rot;
    cj["origin"] = vec_json(c.origin);
    cj["left_shoulder"] = vec_json(c.left_shoulder);
    cj["right_shoulder"] = vec_json(c.right_shoulder);
    cj["left_arm_length"] = c.left_arm_length;
    cj["right_arm_length"] = c.right_arm_length;
    cj["left_sensor"] = c.left_sensor;
    h["calibration"] = cj;
  } else {
    h["calibration"] = nullptr;
  }
  h["metadata"] = rec.metadata;
  return h;
}

core::Vec3 json_vec(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error("expected an array of 3 numbers");
  return core::Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

// An integer member (a whole number in JSON, written as 2 or 2.0), range-checked
// before the conversion: nlohmann's own get<int>() of 1e20 is undefined.
int json_int(const nlohmann::json& h, const char* key, int fallback, int lo, int hi, const std::string& name) {
  if (!h.contains(key)) return fallback;
  const auto& v = h.at(key);
  if (!v.is_number())
    throw fail(core::ErrorKind::kCorrupt, name, 16, key, std::string("expected a whole number, got ") + v.type_name());
  core::Location where;
  where.path = name;
  where.byte_offset = 16;
  where.field = key;
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    throw core::Error(core::ErrorKind::kCorrupt,
                      std::string(key) + " " + v.dump() + " is not a whole number from " + std::to_string(lo) +
                          " to " + std::to_string(hi),
                      where);
  const double d = v.is_number_float() ? v.get<double>()
                                       : static_cast<double>(v.is_number_unsigned() ? static_cast<std::int64_t>(v.get<std::uint64_t>())
                                                                                    : v.get<std::int64_t>());
  return core::to_integer<int>(d, core::ErrorKind::kCorrupt, where, key, lo, hi);
}

}  // namespace

void RawRecording::validate() const {
  if (device_kind.empty())
    throw core::field_error(core::ErrorKind::kInvalidData, "device_kind", "must name the device's record layout");
  if (!(nominal_rate_hz >= 0) || !std::isfinite(nominal_rate_hz) || nominal_rate_hz > core::kMaxFrameRate)
    throw core::field_error(core::ErrorKind::kInvalidData, "nominal_rate_hz",
                            "must be a finite number from 0 to " +
                                std::to_string(static_cast<int>(core::kMaxFrameRate)) +
                                " (the frame-rate limit), got " + std::to_string(nominal_rate_hz));
  if (sensors < 1 || sensors > 8) throw core::field_error(core::ErrorKind::kInvalidData, "sensors", "must be 1..8");
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    if (!std::isfinite(chunks[i].time_s))
      throw core::field_error(core::ErrorKind::kInvalidData, "chunks[" + std::to_string(i) + "].time_s",
                              "must be finite");
    if (i > 0 && chunks[i].time_s < chunks[i - 1].time_s)
      throw core::field_error(core::ErrorKind::kInvalidData, "chunks[" + std::to_string(i) + "].time_s",
                              "goes back in time");
    if (chunks[i].kind > RawChunk::kEvent)
      throw core::field_error(core::ErrorKind::kInvalidData, "chunks[" + std::to_string(i) + "].kind",
                              "must be 0 (bytes) or 1 (event)");
  }
}

std::vector<std::uint8_t> serialise_raw_recording(const RawRecording& rec) {
  rec.validate();
  const std::string header = header_json(rec).dump();
  std::size_t total = 16 + header.size();
  for (const auto& c : rec.chunks) total += kChunkHead + c.bytes.size();
  std::vector<std::uint8_t> out;
  out.reserve(total);
  for (char c : kMagic) out.push_back(static_cast<std::uint8_t>(c));
  put_u32(out, kVersion);
  put_u32(out, static_cast<std::uint32_t>(header.size()));
  out.insert(out.end(), header.begin(), header.end());
  for (const auto& c : rec.chunks) {
    put_f64(out, c.time_s);
    out.push_back(c.kind);
    put_u32(out, static_cast<std::uint32_t>(c.bytes.size()));
    out.insert(out.end(), c.bytes.begin(), c.bytes.end());
  }
  return out;
}

namespace {

// The tracker calibration object of the header.
void read_calibration(const nlohmann::json& cj, TrackerCalibration& c, const std::string& name) {
  const auto& rot = cj.at("rotation");
  if (!rot.is_array() || rot.size() != 9) throw std::runtime_error("rotation must have 9 numbers");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.rotation(r, k) = rot.at(3 * r + k).get<double>();
  c.origin = json_vec(cj.at("origin"));
  c.left_shoulder = json_vec(cj.at("left_shoulder"));
  c.right_shoulder = json_vec(cj.at("right_shoulder"));
  c.left_arm_length = cj.at("left_arm_length").get<double>();
  c.right_arm_length = cj.at("right_arm_length").get<double>();
  c.left_sensor = json_int(cj, "left_sensor", 0, 0, 1, name);
  c.valid = true;
}

// The JSON header (hlen bytes at byte 16) into rec; errors name the field
// being read.
void read_header(const std::uint8_t* data, std::uint32_t hlen, const std::string& name, RawRecording& rec) {
  std::string field = "header";
  try {
    const auto h = nlohmann::json::parse(data + 16, data + 16 + hlen);
    field = "device_kind";
    rec.device_kind = h.at("device_kind").get<std::string>();
    field = "device_name";
    rec.device_name = h.value("device_name", std::string());
    field = "nominal_rate_hz";
    rec.nominal_rate_hz = h.value("nominal_rate_hz", 0.0);
    field = "sensors";
    rec.sensors = json_int(h, "sensors", 2, 1, 8, name);
    field = "clock";
    rec.clock = h.value("clock", std::string("steady"));
    field = "calibration";
    if (h.contains("calibration") && !h["calibration"].is_null())
      read_calibration(h["calibration"], rec.calibration, name);
    field = "metadata";
    if (h.contains("metadata")) rec.metadata = h["metadata"].get<std::map<std::string, std::string>>();
  } catch (const core::Error&) {
    throw;
  } catch (const std::exception& e) {
    throw fail(core::ErrorKind::kCorrupt, name, 16, field, std::string("bad header: ") + e.what());
  }
}

// The chunks from byte pos to the end: each a 13-byte head (time, kind,
// length) and its bytes, in time order.
void read_chunks(const std::uint8_t* data, std::size_t size, std::size_t pos, const std::string& name,
                 RawRecording& rec) {
  while (pos < size) {
    if (size - pos < kChunkHead)
      throw fail(core::ErrorKind::kCorrupt, name, static_cast<std::int64_t>(pos), "chunk",
                 "truncated chunk header (" + std::to_string(size - pos) + " of 13 bytes)");
    RawChunk c;
    c.time_s = get_f64(data + pos);
    c.kind = data[pos + 8];
    const std::uint32_t n = get_u32(data + pos + 9);
    if (c.kind > RawChunk::kEvent)
      throw fail(core::ErrorKind::kCorrupt, name, static_cast<std::int64_t>(pos + 8), "chunk.kind",
                 "chunk kind " + std::to_string(c.kind) + " is neither 0 (bytes) nor 1 (event)");
    if (n > size - pos - kChunkHead)
      throw fail(core::ErrorKind::kCorrupt, name, static_cast<std::int64_t>(pos + 9), "chunk.length",
                 "chunk of " + std::to_string(n) + " bytes runs past the end of the file");
    if (!std::isfinite(c.time_s) || (!rec.chunks.empty() && c.time_s < rec.chunks.back().time_s))
      throw fail(core::ErrorKind::kCorrupt, name, static_cast<std::int64_t>(pos), "chunk.time_s",
                 "chunk time is not finite or goes back in time");
    c.bytes.assign(data + pos + kChunkHead, data + pos + kChunkHead + n);
    rec.chunks.push_back(std::move(c));
    pos += kChunkHead + n;
  }
}

}  // namespace

RawRecording parse_raw_recording(const std::uint8_t* data, std::size_t size, const std::string& name) {
  if (size < 16 || std::memcmp(data, kMagic, 8) != 0)
    throw fail(core::ErrorKind::kNotFormat, name, 0, "magic",
               "not a raw tracker recording (expected the 8 bytes 'MMRAWREC' at the start)");
  const std::uint32_t version = get_u32(data + 8);
  if (version != kVersion)
    throw fail(core::ErrorKind::kUnsupported, name, 8, "version",
               "format version " + std::to_string(version) + " is not supported (this build reads 1)");
  const std::uint32_t hlen = get_u32(data + 12);
  if (hlen > size - 16)
    throw fail(core::ErrorKind::kCorrupt, name, 12, "header",
               "header length " + std::to_string(hlen) + " runs past the end of the file (" +
                   std::to_string(size) + " bytes)");
  RawRecording rec;
  read_header(data, hlen, name, rec);
  read_chunks(data, size, 16 + hlen, name, rec);
  try {
    rec.validate();
  } catch (const core::Error& e) {
    core::Location where = e.where();
    where.path = name;
    throw core::Error(core::ErrorKind::kCorrupt, e.message(), where);
  }
  return rec;
}

void write_raw_recording(const RawRecording& rec, const std::string& path) {
  core::write_file_atomically(path, serialise_raw_recording(rec));
}

RawRecording read_raw_recording(const std::string& path) {
  const std::string bytes = core::read_file(path);
  return parse_raw_recording(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), path);
}

}  // namespace midimotion::io
