// The wire format: every message comes back as it went, bit for bit; whatever is short, long,
// foreign, of another version, corrupt or ill-formed is refused with its reason.
#include "link/wire.h"

#include <gtest/gtest.h>

#include <cmath>

#include <zlib.h>

#include <cstring>
#include <limits>

#include "link/net.h"

namespace heli::link {
namespace {

NavEstimate SomeNav() {
  NavEstimate n;
  n.t_us = 1'234'567, n.available_us = 1'274'567;
  n.p_ne = {1.5, -2.25}, n.v_ne = {0.125, 1e-17};
  n.height = 20.000000000000004, n.height_rate = -0.3, n.psi = 3.1, n.psi_rate = -1e-300;
  for (int i = 0; i < 64; ++i) n.covariance(i / 8, i % 8) = 0.1 * i - 3.3;
  n.features_used = 7, n.features_tracked = 11;
  n.status = NavStatus::kCoasting;
  n.aided = true;
  n.sensor_faults = kAltimeterStuck | kAccelBias;
  n.hpl_m = 0.4321;
  n.integrity = Integrity::kDegraded;
  n.integrity_reasons = kIntegrityCoasting | kIntegrityNoInertialCheck;
  n.target.status = TargetStatus::kTracking;
  n.target.p_ne_from_target = {0.7, 0.8};
  n.target.covariance(2, 3) = 0.25;
  n.target.score = 0.93;
  n.target.hpl_m = 0.25;
  n.target.integrity = Integrity::kDegraded;
  n.target.integrity_reasons = kIntegrityFeatureExcluded | kIntegrityCoasting;
  return n;
}

SensorFrame SomeFrame() {
  SensorFrame f;
  f.t_us = 40'000;
  f.control = true;
  f.field_seq = 17;
  f.field_t_us = 39'000;
  f.reference = {1, 2, 20, -0.5, 3, 4, true, false};
  ImuSample imu;
  imu.t_us = 35'000, imu.f_body = {0.1, 0.2, -9.8}, imu.omega_body = {1e-3, -2e-3, 3e-3}, imu.valid = true;
  f.imu = {imu, imu};
  AhrsSample ahrs;
  ahrs.t_us = 40'000, ahrs.phi = 0.01, ahrs.theta = -0.02, ahrs.psi = 1.0, ahrs.valid = true;
  f.ahrs = {ahrs};
  AltimeterSample alt;
  alt.t_us = 40'000, alt.range = 20.1, alt.valid = false;
  f.altimeter = {alt};
  ServoSample servo;
  servo.t_us = 40'000, servo.command = {0.61, -0.5, -0.2, -0.1}, servo.position = {0.6, -0.48, -0.18, -0.1};
  servo.command_since_us = 21'000, servo.valid = true;
  f.servo = {servo};
  return f;
}

template <class T>
T RoundTrip(const T& m, std::uint32_t seq = 5) {
  const std::vector<std::uint8_t> bytes = Encode(seq, m);
  const DecodeResult r = Decode(bytes, kMaxStreamPayloadBytes);
  EXPECT_TRUE(r.packet) << DecodeErrorName(r.error);
  if (!r.packet) return {};
  EXPECT_EQ(r.packet->seq, seq);
  EXPECT_TRUE(std::holds_alternative<T>(r.packet->message));
  return std::get<T>(r.packet->message);
}

void ExpectSameNav(const NavEstimate& a, const NavEstimate& b) {
  EXPECT_EQ(a.t_us, b.t_us);
  EXPECT_EQ(a.available_us, b.available_us);
  EXPECT_EQ(a.p_ne, b.p_ne);
  EXPECT_EQ(a.v_ne, b.v_ne);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.psi_rate, b.psi_rate);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.features_used, b.features_used);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.aided, b.aided);
  EXPECT_EQ(a.sensor_faults, b.sensor_faults);
  EXPECT_EQ(a.hpl_m, b.hpl_m);
  EXPECT_EQ(a.integrity, b.integrity);
  EXPECT_EQ(a.integrity_reasons, b.integrity_reasons);
  EXPECT_EQ(a.target.status, b.target.status);
  EXPECT_EQ(a.target.covariance, b.target.covariance);
  EXPECT_EQ(a.target.score, b.target.score);
  EXPECT_EQ(a.target.hpl_m, b.target.hpl_m);
  EXPECT_EQ(a.target.integrity, b.target.integrity);
  EXPECT_EQ(a.target.integrity_reasons, b.target.integrity_reasons);
}

TEST(WireTest, AnEstimateWithoutAPositionKeepsItsInfiniteProtectionLevel) {
  // GIVEN an estimate before the observer starts (no position: HPL infinite, unusable, lost)
  CommandMsg m;
  m.nav = NavEstimate{};
  ASSERT_TRUE(std::isinf(m.nav.hpl_m));
  const CommandMsg back = RoundTrip(m);
  EXPECT_TRUE(std::isinf(back.nav.hpl_m));
  EXPECT_TRUE(std::isinf(back.nav.target.hpl_m));
  EXPECT_EQ(back.nav.integrity, Integrity::kUnusable);
  EXPECT_EQ(back.nav.integrity_reasons, kIntegrityLost);
}

TEST(WireTest, TheHighestReasonBitComesBackAndABitAboveItIsRefused) {
  // GIVEN an estimate out of range (the highest reason bit) and one with the bit above it
  CommandMsg m;
  m.nav.integrity_reasons = kIntegrityOutOfRange | kIntegrityCoasting;
  m.nav.integrity = Integrity::kDegraded;
  EXPECT_EQ(RoundTrip(m).nav.integrity_reasons, kIntegrityOutOfRange | kIntegrityCoasting);
  m.nav.integrity_reasons = 1u << kIntegrityReasonCount;
  EXPECT_EQ(Decode(Encode(1, m), kMaxStreamPayloadBytes).error, DecodeError::kPayload);
}

TEST(WireTest, ASensorFrameComesBackBitForBit) {
  const SensorFrame f = SomeFrame();
  const SensorFrame g = RoundTrip(f);
  EXPECT_EQ(g.t_us, f.t_us);
  EXPECT_EQ(g.control, f.control);
  EXPECT_EQ(g.field_seq, f.field_seq);
  EXPECT_EQ(g.field_t_us, f.field_t_us);
  EXPECT_EQ(g.reference.psi, f.reference.psi);
  EXPECT_EQ(g.reference.follow_target, true);
  EXPECT_EQ(g.reference.fly, false);
  ASSERT_EQ(g.imu.size(), 2u);
  EXPECT_EQ(g.imu[1].f_body, f.imu[1].f_body);
  EXPECT_EQ(g.imu[1].omega_body, f.imu[1].omega_body);
  ASSERT_EQ(g.ahrs.size(), 1u);
  EXPECT_EQ(g.ahrs[0].theta, f.ahrs[0].theta);
  ASSERT_EQ(g.altimeter.size(), 1u);
  EXPECT_FALSE(g.altimeter[0].valid);
  EXPECT_EQ(g.altimeter[0].range, 20.1);
  ASSERT_EQ(g.servo.size(), 1u);
  EXPECT_EQ(g.servo[0].command, f.servo[0].command);
  EXPECT_EQ(g.servo[0].command_since_us, 21'000);
  EXPECT_EQ(g.servo[0].position, f.servo[0].position);
  EXPECT_TRUE(g.servo[0].valid);
}

TEST(WireTest, ACommandAndAVisionCycleComeBackBitForBit) {
  CommandMsg c;
  c.ack_seq = 99, c.t_us = 80'000;
  c.command = Command{80'000, 0.1, -0.2, 0.3, -0.4};
  c.nav = SomeNav();
  c.status.mode = 0, c.status.phase = 2, c.status.position_model_running = true;
  c.status.model_north_m = 0.5, c.status.inner_model = {1, 2, 3, 4};
  c.status.servo_faults = kServoLatCyclic | kServoPedal;
  c.counters.frames_lost = 3, c.counters.vision_cycles = 8;
  const CommandMsg d = RoundTrip(c);
  EXPECT_EQ(d.ack_seq, 99u);
  ASSERT_TRUE(d.command);
  EXPECT_EQ(d.command->Sticks(), c.command->Sticks());
  ExpectSameNav(d.nav, c.nav);
  EXPECT_EQ(d.status.inner_model, c.status.inner_model);
  EXPECT_EQ(d.status.servo_faults, c.status.servo_faults);
  EXPECT_EQ(d.counters.frames_lost, 3u);
  EXPECT_EQ(d.counters.vision_cycles, 8u);

  VisionCycleMsg v{4, 120'000, SomeNav(), {{3, 1, 10.5, 20.25, 10.75, 20.5, 0.97, 0.5, 1.2, 0.9}}};
  const VisionCycleMsg w = RoundTrip(v);
  ExpectSameNav(w.nav, v.nav);
  ASSERT_EQ(w.features.size(), 1u);
  EXPECT_EQ(w.features[0].measured_v_px, 20.5);
  EXPECT_EQ(w.features[0].mean_nis, 0.9);
}

TEST(WireTest, AFieldComesBackPixelForPixelWithoutItsStridePadding) {
  FieldMsg f;
  f.field_seq = 3, f.cycle_us = 40'000;
  f.image.width = 5, f.image.height = 3, f.image.stride = 8;
  f.image.parity = FieldParity::kOdd, f.image.exposure_start_us = 38'000, f.image.exposure_end_us = 40'000;
  for (int i = 0; i < 24; ++i) f.image.pixels.push_back(static_cast<std::uint8_t>(i));
  const FieldMsg g = RoundTrip(f);
  EXPECT_EQ(g.image.width, 5);
  EXPECT_EQ(g.image.stride, 5);
  EXPECT_EQ(g.image.parity, FieldParity::kOdd);
  EXPECT_EQ(g.image.t_us(), f.image.t_us());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_EQ(g.image.at(r, c), f.image.at(r, c));
}

TEST(WireTest, AnEmptyFieldComesBackEmptyWithItsTimes) {
  FieldMsg f;
  f.field_seq = 4, f.cycle_us = 80'000;
  f.image.exposure_start_us = 78'000, f.image.exposure_end_us = 80'000;  // none delivered, due then
  const FieldMsg g = RoundTrip(f);
  EXPECT_EQ(g.image.width, 0);
  EXPECT_EQ(g.image.height, 0);
  EXPECT_TRUE(g.image.pixels.empty());
  EXPECT_EQ(g.image.t_us(), 79'000);
}

TEST(WireTest, TheHelloCarriesItsTextAndNumbersExactly) {
  Hello h{LinkMode::kRealtime, 4242, "vision: {}\n", {0.1, 1.0 / 3.0}};
  const Hello g = RoundTrip(h);
  EXPECT_EQ(g.mode, LinkMode::kRealtime);
  EXPECT_EQ(g.udp_port, 4242);
  EXPECT_EQ(g.config_yaml, h.config_yaml);
  EXPECT_EQ(g.design_point, h.design_point);
}

TEST(WireTest, EachDamageIsRefusedWithItsReason) {
  const std::vector<std::uint8_t> good = Encode(1, SomeFrame());
  const auto refuse = [](std::vector<std::uint8_t> b, std::size_t max = kMaxDatagramBytes) {
    const DecodeResult r = Decode(b, max);
    EXPECT_FALSE(r.packet);
    return r.error;
  };
  EXPECT_EQ(refuse({good.begin(), good.begin() + 10}), DecodeError::kShort);
  auto b = good;
  b[0] = 'X';
  EXPECT_EQ(refuse(b), DecodeError::kMagic);
  b = good;
  b[4] = kProtocolVersion + 1;  // the next version (little-endian u16)
  EXPECT_EQ(refuse(b), DecodeError::kVersion);
  b[4] = kProtocolVersion - 1;  // the one before
  EXPECT_EQ(refuse(b), DecodeError::kVersion);
  b = good;
  b[6] = 99;
  EXPECT_EQ(refuse(b), DecodeError::kType);
  b = good;
  b.push_back(0);  // one byte more than the header says
  EXPECT_EQ(refuse(b), DecodeError::kLength);
  EXPECT_EQ(refuse(good, 16), DecodeError::kLength);  // more than this channel takes
  b = good;
  b[kHeaderBytes + 3] ^= 0x10;
  EXPECT_EQ(refuse(b), DecodeError::kChecksum);
}

// Signs a message again after a change, as a buggy or hostile peer would (docs/protocol.md:
// CRC-32 of the header with its CRC field zeroed, then the payload).
void Resign(std::vector<std::uint8_t>& b) {
  std::memset(b.data() + 16, 0, 4);
  const auto crc = static_cast<std::uint32_t>(crc32(0L, b.data(), static_cast<uInt>(b.size())));
  std::memcpy(b.data() + 16, &crc, 4);
}

TEST(WireTest, AnIllFormedPayloadWithAValidChecksumIsRefused) {
  SensorFrame f = SomeFrame();
  f.ahrs[0].phi = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Decode(Encode(1, f), kMaxDatagramBytes).error, DecodeError::kPayload);
  // A sample count larger than the bytes that follow: a refusal, not an allocation.
  std::vector<std::uint8_t> b = Encode(1, SensorFrame{});
  const std::size_t imu_count_at = kHeaderBytes + 8 + 1 + 1 + 4 + 8 + 6 * 8 + 2;
  ASSERT_EQ(b[imu_count_at], 0);
  b[imu_count_at] = 31;
  Resign(b);
  EXPECT_EQ(Decode(b, kMaxDatagramBytes).error, DecodeError::kPayload);
  b[imu_count_at] = 0;
  Resign(b);
  EXPECT_TRUE(Decode(b, kMaxDatagramBytes).packet);  // the re-signing is right
  // A flag byte that is neither 0 nor 1.
  b[kHeaderBytes + 8] = 2;
  Resign(b);
  EXPECT_EQ(Decode(b, kMaxDatagramBytes).error, DecodeError::kPayload);
}

TEST(StreamReaderTest, CutsAStreamIntoMessagesWhateverTheReadsAndBreaksOnAForeignHeader) {
  std::vector<std::uint8_t> stream;
  for (std::uint32_t i = 1; i <= 3; ++i) {
    const auto m = Encode(i, SomeFrame());
    stream.insert(stream.end(), m.begin(), m.end());
  }
  StreamReader reader(kMaxStreamPayloadBytes);
  std::vector<std::uint32_t> seqs;
  for (std::size_t at = 0; at < stream.size(); at += 7) {  // in 7-byte reads
    reader.Feed({stream.data() + at, std::min<std::size_t>(7, stream.size() - at)});
    while (auto m = reader.Next()) seqs.push_back(Decode(*m, kMaxStreamPayloadBytes).packet->seq);
  }
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_FALSE(reader.broken());
  const std::vector<std::uint8_t> junk(64, 0xAB);
  reader.Feed(junk);
  EXPECT_FALSE(reader.Next());
  EXPECT_TRUE(reader.broken());
  EXPECT_EQ(reader.error(), DecodeError::kMagic);
}

TEST(StreamReaderTest, AHeaderAnnouncingMoreThanTheChannelTakesBreaksTheStreamWithoutWaitingForIt) {
  auto m = Encode(1, SomeFrame());
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(m.data() + 12, &huge, 4);
  StreamReader reader(1 << 20);
  reader.Feed(m);
  EXPECT_FALSE(reader.Next());
  EXPECT_TRUE(reader.broken());
  EXPECT_EQ(reader.error(), DecodeError::kLength);
}

}  // namespace
}  // namespace heli::link
