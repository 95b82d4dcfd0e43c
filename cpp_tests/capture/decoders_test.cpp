// Decoders against byte streams built here from the documented layouts
// (see midimotion/capture/decoders.h), with exact expected values.
#include "midimotion/capture/decoders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace midimotion;
using capture::Sample;

namespace {

using Bytes = std::vector<std::uint8_t>;

void le16(Bytes& b, int v) {
  const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
  b.push_back(u & 0xff);
  b.push_back(u >> 8);
}
void le32f(Bytes& b, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) b.push_back((u >> (8 * i)) & 0xff);
}

// One Hydra controller block (22 bytes): mm, quaternion counts, buttons.
void hydra_block(Bytes& b, int x, int y, int z, int qw, int qx, int qy, int qz, int buttons) {
  le16(b, x), le16(b, y), le16(b, z);
  le16(b, qw), le16(b, qx), le16(b, qy), le16(b, qz);
  b.push_back(static_cast<std::uint8_t>(buttons));
  le16(b, 0), le16(b, 0);  // joystick
  b.push_back(0);          // trigger
  b.push_back(0), b.push_back(0);
}
Bytes hydra_report(int counter, const int l[3], const int r[3]) {
  Bytes b(8, 0);
  b[7] = static_cast<std::uint8_t>(counter);
  hydra_block(b, l[0], l[1], l[2], 16384, 0, 0, 16384, 0x21);
  hydra_block(b, r[0], r[1], r[2], 32767, 0, 0, 0, 0);
  return b;
}

// Isotrak II: 17 data bytes -> groups of 7 + a high-bit byte, sync bit on byte 0.
Bytes isotrak_wire(const Bytes& d) {
  Bytes out;
  for (std::size_t k = 0; k < d.size(); k += 7) {
    std::uint8_t high = 0;
    const std::size_t n = std::min<std::size_t>(7, d.size() - k);
    for (std::size_t j = 0; j < n; ++j) {
      out.push_back(d[k + j] & 0x7f);
      if (d[k + j] & 0x80) high |= 1 << j;
    }
    out.push_back(high);
  }
  out[0] |= 0x80;
  return out;
}
Bytes isotrak_data(char station, char status, int x, int y, int z, int qw, int qx, int qy, int qz) {
  Bytes d = {'0', static_cast<std::uint8_t>(station), static_cast<std::uint8_t>(status)};
  le16(d, x), le16(d, y), le16(d, z), le16(d, qw), le16(d, qx), le16(d, qy), le16(d, qz);
  return d;
}

Bytes fastrak_record(char station, char status, float x, float y, float z, float qw, float qx, float qy,
                     float qz) {
  Bytes b = {'0', static_cast<std::uint8_t>(station), static_cast<std::uint8_t>(status)};
  for (float f : {x, y, z, qw, qx, qy, qz}) le32f(b, f);
  return b;
}

std::vector<Sample> feed(capture::Decoder& d, const Bytes& b, double t) {
  std::vector<Sample> out;
  d.feed(b.data(), b.size(), t, out);
  return out;
}

}  // namespace

TEST(HydraDecoder, DecodesBothControllersExactly) {
  const int l[3] = {-100, 200, -300}, r[3] = {150, 250, -50};
  Bytes rep = hydra_report(42, l, r);
  ASSERT_EQ(rep.size(), 52u);
  capture::HydraDecoder d;
  auto s = feed(d, rep, 1.5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].sensor, 0);
  EXPECT_EQ(s[1].sensor, 1);
  EXPECT_EQ(s[0].sequence, 42);
  EXPECT_DOUBLE_EQ(s[0].time_s, 1.5);
  EXPECT_DOUBLE_EQ(s[0].position.x(), -0.1);
  EXPECT_DOUBLE_EQ(s[0].position.y(), 0.2);
  EXPECT_DOUBLE_EQ(s[0].position.z(), -0.3);
  EXPECT_NEAR(s[0].quat_wxyz[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s[0].quat_wxyz[3], std::sqrt(0.5), 1e-12);
  EXPECT_EQ(s[0].buttons, 0x21);
  EXPECT_DOUBLE_EQ(s[1].position.x(), 0.15);
  EXPECT_DOUBLE_EQ(s[1].position.z(), -0.05);
  EXPECT_NEAR(s[1].quat_wxyz[0], 1.0, 1e-12);
  EXPECT_EQ(d.stats().hemisphere_flips, 0u);
}

TEST(HydraDecoder, WrongSizeReportIsSkippedWithAWarning) {
  capture::HydraDecoder d;
  Bytes small(20, 0);
  EXPECT_TRUE(feed(d, small, 0).empty());
  EXPECT_EQ(d.stats().bad_reports, 1u);
  ASSERT_EQ(d.warnings().size(), 1u);
  EXPECT_NE(d.warnings()[0].message.find("52"), std::string::npos);
}

TEST(HydraDecoder, HemisphereFlipsAreUndone) {
  capture::HydraDecoder d;
  // Start docked but reported mirrored: controller 0 on +x is flipped to -x.
  const int l0[3] = {120, -40, 60}, r0[3] = {130, 10, 20};
  auto s = feed(d, hydra_report(0, l0, r0), 0);
  EXPECT_DOUBLE_EQ(s[0].position.x(), -0.12);
  EXPECT_DOUBLE_EQ(s[0].position.y(), 0.04);
  EXPECT_DOUBLE_EQ(s[1].position.x(), 0.13);  // controller 1 was on its own side
  EXPECT_EQ(d.stats().hemisphere_flips, 1u);
  // Controller 0 moves 1 cm in y; the base now reports it the other way round
  // ((mirrored -> direct): the continuity test keeps the track.
  const int l1[3] = {-120, 50, -60}, r1[3] = {-130, -10, -20};  // controller 1 flips too
  s = feed(d, hydra_report(1, l1, r1), 0.004);
  EXPECT_DOUBLE_EQ(s[0].position.x(), -0.12);
  EXPECT_DOUBLE_EQ(s[0].position.y(), 0.05);
  EXPECT_DOUBLE_EQ(s[0].position.z(), -0.06);
  EXPECT_DOUBLE_EQ(s[1].position.x(), 0.13);
  EXPECT_DOUBLE_EQ(s[1].position.y(), 0.01);
  EXPECT_EQ(d.stats().hemisphere_flips, 3u);
  // Without the fix the raw values pass through.
  capture::HydraDecoder raw(false);
  s = feed(raw, hydra_report(0, l0, r0), 0);
  EXPECT_DOUBLE_EQ(s[0].position.x(), 0.12);
  // The state survives a save/restore (raw recordings that start mid-stream).
  capture::HydraDecoder restored;
  restored.restore_state(d.save_state());
  const int l2[3] = {-121, 51, -60}, r2[3] = {-131, -11, -20};
  s = feed(restored, hydra_report(2, l2, r2), 0.008);
  EXPECT_DOUBLE_EQ(s[0].position.x(), -0.121);
  EXPECT_DOUBLE_EQ(s[1].position.x(), 0.131);
}

TEST(IsotrakDecoder, DecodesAHandBuiltRecord) {
  // '0' '1' ' ' x=1000 y=-2000 z=300 q=(23170, -23170, 0, 0), written by hand:
  const Bytes wire = {0xB0, 0x31, 0x20, 0x68, 0x03, 0x30, 0x78, 0x48,   // group 1 + high bits
                      0x2C, 0x01, 0x02, 0x5A, 0x7E, 0x25, 0x00, 0x24,   // group 2 + high bits
                      0x00, 0x00, 0x00, 0x00};                           // group 3 + high bits
  ASSERT_EQ(wire, isotrak_wire(isotrak_data('1', ' ', 1000, -2000, 300, 23170, -23170, 0, 0)));
  capture::IsotrakDecoder d;
  auto s = feed(d, wire, 2.0);
  ASSERT_EQ(s.size(), 1u);
  const double k = 1.6632 / 32767.0;
  EXPECT_EQ(s[0].sensor, 0);
  EXPECT_DOUBLE_EQ(s[0].position.x(), 1000 * k);
  EXPECT_DOUBLE_EQ(s[0].position.y(), -2000 * k);
  EXPECT_DOUBLE_EQ(s[0].position.z(), 300 * k);
  EXPECT_NEAR(s[0].quat_wxyz[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s[0].quat_wxyz[1], -std::sqrt(0.5), 1e-12);
  EXPECT_EQ(s[0].status, 0);
  EXPECT_EQ(s[0].sequence, -1);
  EXPECT_EQ(d.stats().bytes_discarded, 0u);
}

TEST(IsotrakDecoder, ResyncsAfterGarbageAndAFalseSyncByte) {
  Bytes stream = {0x12, 0x55, 0x7f};           // no sync bit: skipped
  stream.push_back(0x81);                      // a false record start...
  stream.push_back(0x01);
  const Bytes rec = isotrak_wire(isotrak_data('2', ' ', -5, 7, 9, 32767, 0, 0, 0));
  stream.insert(stream.end(), rec.begin(), rec.end());  // ...cut short by a real one
  capture::IsotrakDecoder d;
  auto s = feed(d, stream, 0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].sensor, 1);
  EXPECT_DOUBLE_EQ(s[0].position.x(), -5 * capture::IsotrakDecoder::kPositionScale);
  EXPECT_EQ(d.stats().bytes_discarded, 5u);
  EXPECT_GE(d.stats().resyncs, 2u);
  EXPECT_FALSE(d.warnings().empty());
}

TEST(IsotrakDecoder, RecordSplitAcrossReadsKeepsTheFirstBytesTime) {
  const Bytes rec = isotrak_wire(isotrak_data('1', ' ', 10, 20, 30, 32767, 0, 0, 0));
  capture::IsotrakDecoder d;
  EXPECT_TRUE(feed(d, Bytes(rec.begin(), rec.begin() + 7), 1.0).empty());
  auto s = feed(d, Bytes(rec.begin() + 7, rec.end()), 1.25);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(s[0].position.z(), 30 * capture::IsotrakDecoder::kPositionScale);
}

TEST(IsotrakDecoder, StatusAndStylusBytes) {
  Bytes stream = isotrak_wire(isotrak_data('1', '@', 1, 2, 3, 32767, 0, 0, 0));
  const Bytes bad = isotrak_wire(isotrak_data('2', 'E', 1, 2, 3, 32767, 0, 0, 0));
  stream.insert(stream.end(), bad.begin(), bad.end());
  capture::IsotrakDecoder d;
  auto s = feed(d, stream, 0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].buttons, 1);
  EXPECT_EQ(s[0].status, 0);
  EXPECT_EQ(s[1].status, 'E');
  EXPECT_EQ(d.stats().status_records, 1u);
  ASSERT_EQ(d.warnings().size(), 1u);
  EXPECT_NE(d.warnings()[0].message.find("0x45"), std::string::npos);
}

TEST(FastrakDecoder, DecodesAHandBuiltRecord) {
  const Bytes rec = fastrak_record('1', ' ', 10.0f, -20.5f, 30.25f, 0.5f, 0.5f, 0.5f, 0.5f);
  ASSERT_EQ(rec.size(), 31u);
  EXPECT_EQ(rec[3], 0x00);  // 10.0f = 0x41200000, little-endian
  EXPECT_EQ(rec[6], 0x41);
  capture::FastrakDecoder d;
  auto s = feed(d, rec, 3.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].position.x(), 0.1);
  EXPECT_DOUBLE_EQ(s[0].position.y(), -0.205);
  EXPECT_DOUBLE_EQ(s[0].position.z(), 0.3025);
  EXPECT_DOUBLE_EQ(s[0].quat_wxyz[2], 0.5);
}

TEST(FastrakDecoder, ResyncSplitAndStatus) {
  Bytes stream = {'0', '9', 0x00, '0', '1', 'x', 0xff, 0xff, 0xff, 0xff};  // garbage, incl. false starts
  const Bytes a = fastrak_record('3', ' ', 1, 2, 3, 1, 0, 0, 0);
  const Bytes b = fastrak_record('4', 'E', -1, -2, -3, 0, 1, 0, 0);
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), b.begin(), b.end());
  capture::FastrakDecoder d;
  std::vector<Sample> s;
  // Deliver in awkward pieces of 7 bytes.
  for (std::size_t k = 0; k < stream.size(); k += 7) {
    const std::size_t n = std::min<std::size_t>(7, stream.size() - k);
    d.feed(stream.data() + k, n, 0.01 * k, s);
  }
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].sensor, 2);
  EXPECT_DOUBLE_EQ(s[0].position.y(), 0.02);
  EXPECT_DOUBLE_EQ(s[0].time_s, 0.07);  // its first byte ('0' at offset 10) came in the piece at 7
  EXPECT_EQ(s[1].sensor, 3);
  EXPECT_EQ(s[1].status, 'E');
  EXPECT_DOUBLE_EQ(s[1].quat_wxyz[1], 1.0);
  EXPECT_EQ(d.stats().bytes_discarded, 10u);
  EXPECT_EQ(d.stats().status_records, 1u);
}

TEST(Encoders, RoundTripThroughTheDecoders) {
  capture::SensorState l, r;
  l.position = core::Vec3(-0.2345, 0.5678, 1.0123);
  r.position = core::Vec3(0.3, -0.1, 0.75);
  l.quat_wxyz = Eigen::Vector4d(0.9, 0.1, -0.3, 0.2).normalized();
  r.quat_wxyz = Eigen::Vector4d(1, 0, 0, 0);
  capture::HydraDecoder h;
  auto s = feed(h, capture::encode_hydra_report(7, l, r), 0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_LE((s[0].position - l.position).norm(), 0.0009);  // 1 mm quantisation
  EXPECT_LE((s[0].quat_wxyz - l.quat_wxyz).norm(), 1e-4);
  capture::IsotrakDecoder i;
  s = feed(i, capture::encode_isotrak_record(1, ' ', l), 0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_LE((s[0].position - l.position).norm(), 1e-4);
  capture::FastrakDecoder f;
  s = feed(f, capture::encode_fastrak_record(2, ' ', r), 0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].sensor, 1);
  EXPECT_LE((s[0].position - r.position).norm(), 1e-6);
}

TEST(Decoders, UnknownKindNamesTheKnownOnes) {
  try {
    capture::make_decoder("liberty");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    EXPECT_NE(e.message().find("isotrak2"), std::string::npos);
  }
}
