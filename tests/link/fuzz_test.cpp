// Hostile input at both ends of a live link on loopback: random datagrams, valid messages
// with bytes flipped, messages re-signed around a garbage payload (which only the payload
// checks catch), from the peer's own port and from a stranger's, and finally junk down the
// stream. Neither end crashes or lets a queue grow (the CI runs this under AddressSanitizer
// and UBSan); each refusal is counted; the link still works afterwards.
#include <gtest/gtest.h>

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "core/rng.h"
#include "link/endpoints.h"

namespace heli::link {
namespace {

constexpr int kPacketsPerEnd = 60'000;  // 1.2e5 in all, and as many decodes again below

void Resign(std::vector<std::uint8_t>& b) {
  if (b.size() < kHeaderBytes) return;
  std::memset(b.data() + 16, 0, 4);
  const auto crc = static_cast<std::uint32_t>(crc32(0L, b.data(), static_cast<uInt>(b.size())));
  std::memcpy(b.data() + 16, &crc, 4);
}

// One hostile datagram: random bytes (kind 0), a valid message damaged (1), cut or padded and
// re-signed (2), damaged and re-signed (3).
std::vector<std::uint8_t> Hostile(Rng& rng, const std::vector<std::vector<std::uint8_t>>& valid,
                                  std::uint64_t* kind_out = nullptr) {
  const std::uint64_t kind = rng.Bits() % 4;
  if (kind_out) *kind_out = kind;
  if (kind == 0) {
    std::vector<std::uint8_t> b(rng.Bits() % 2000);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng.Bits());
    return b;
  }
  std::vector<std::uint8_t> b = valid[rng.Bits() % valid.size()];
  const int flips = 1 + static_cast<int>(rng.Bits() % 8);
  for (int i = 0; i < flips; ++i) b[rng.Bits() % b.size()] = static_cast<std::uint8_t>(rng.Bits());
  if (kind == 2) b.resize(rng.Bits() % (b.size() + 64), 0xEE);  // cut short or padded
  if (kind >= 2) Resign(b);  // past the checksum: only the header and payload checks remain
  return b;
}

std::vector<std::vector<std::uint8_t>> ValidMessages() {
  SensorFrame frame;
  frame.t_us = 20'000, frame.control = true, frame.field_seq = 3;
  frame.imu.resize(4);
  frame.ahrs.resize(1);
  frame.altimeter.resize(1);
  CommandMsg command;
  command.command = Command{};
  VisionCycleMsg cycle;
  cycle.features.resize(12);
  FieldMsg field;
  field.image.width = field.image.stride = 64, field.image.height = 16;
  field.image.pixels.assign(64 * 16, 128);
  return {Encode(7, frame), Encode(8, command), Encode(9, cycle), Encode(10, field), Encode(11, Bye{}),
          Encode(12, HelloAck{1, "x"})};
}

// The two ends of a real-time link on loopback, connected.
struct Pair {
  SimLink sim;
  std::unique_ptr<OnboardLink> onboard;
  Endpoint sim_udp, onboard_udp;
  explicit Pair(const LinkParams& params = {})
      : sim(params, LinkMode::kRealtime, 1, MakeEndpoint("127.0.0.1", 0)) {
    std::thread connect([this] {
      onboard = std::make_unique<OnboardLink>(sim.listening(), 5000);
      onboard->SendHelloAck("fuzz");
    });
    onboard_udp = MakeEndpoint("127.0.0.1", sim.Connect(Hello{LinkMode::kRealtime, 0, "", {}}).udp_port);
    connect.join();
    sim_udp = MakeEndpoint("127.0.0.1", onboard->hello().udp_port);
  }
  void Drain() {
    sim.Pump(0);
    onboard->Pump(0);
    while (onboard->TakeFrame()) {
    }
    while (sim.TakeCommand()) {
    }
    while (sim.TakeVisionCycle()) {
    }
  }
};

TEST(FuzzTest, HostileDatagramsAtBothEndsAreCountedAndHonestOnesStillAccountedFor) {
  Pair link;
  Rng rng = Rng::ForStream(2026, "fuzz");
  const auto valid = ValidMessages();
  UdpSocket stranger(MakeEndpoint("127.0.0.1", 0));
  for (int i = 0; i < kPacketsPerEnd; ++i) {
    const auto bytes = Hostile(rng, valid);
    if (bytes.empty()) continue;
    link.sim.SendRawDatagram(bytes);       // at the on-board end, from the simulation's own port
    link.onboard->SendRawDatagram(bytes);  // at the simulation's end, from the on-board port
    if (i % 64 == 0) link.Drain();
  }
  link.Drain();
  // Some of the damaged messages are whole again (a flip of a byte to itself): what counts is
  // that every other one was refused and none crashed anything.
  EXPECT_GT(link.onboard->counters().rejected, static_cast<std::uint32_t>(kPacketsPerEnd / 2));
  EXPECT_GT(link.sim.stats().rejected, static_cast<std::uint64_t>(kPacketsPerEnd / 2));

  // From a stranger's port a valid message is not taken either: it is not the peer's.
  const auto onboard_before = link.onboard->counters().rejected;
  const auto sim_before = link.sim.stats().rejected;
  for (int i = 0; i < 100; ++i) {
    stranger.SendTo(link.onboard_udp, valid[0]);
    stranger.SendTo(link.sim_udp, valid[1]);
  }
  for (int i = 0; i < 50; ++i) {
    link.Drain();
    if (link.onboard->counters().rejected >= onboard_before + 100 && link.sim.stats().rejected >= sim_before + 100) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(link.onboard->counters().rejected, onboard_before + 100);
  EXPECT_EQ(link.sim.stats().rejected, sim_before + 100);

  // Honest frames afterwards are all accounted for, none refused: taken, or (behind a forged
  // sequence number that got through re-signed: the link trusts its peer's address, it
  // cannot tell a forger on it) stale.
  const OnboardCounters before = link.onboard->counters();
  for (int i = 0; i < 100; ++i) {
    SensorFrame frame;
    frame.t_us = i;
    link.sim.SendFrame(frame, 0.0);
    if (i % 16 == 0) link.Drain();
  }
  for (int i = 0; i < 50; ++i) {
    link.Drain();
    const OnboardCounters& c = link.onboard->counters();
    if (c.frames + c.frames_stale >= before.frames + before.frames_stale + 100) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const OnboardCounters& after = link.onboard->counters();
  EXPECT_EQ(after.frames + after.frames_stale, before.frames + before.frames_stale + 100);
  EXPECT_EQ(after.rejected, before.rejected);
  EXPECT_FALSE(link.onboard->closed());
}

TEST(LiveLinkTest, AnOutageHoldsBothDirectionsForItsWindowOfSimulatedTimeOnly) {
  // GIVEN a real-time link with an outage from 1 s to 2 s of simulated time
  LinkParams params;
  params.faults.outages = {{1.0, 2.0}};
  Pair link(params);
  SimLink& sim = link.sim;
  std::unique_ptr<OnboardLink>& onboard = link.onboard;
  const auto send = [&sim](double t_s) {
    SensorFrame frame;
    frame.t_us = UsFromSeconds(t_s), frame.control = true;
    sim.SendFrame(frame, t_s);
  };
  const auto take_frame = [&onboard] {
    for (int i = 0; i < 100; ++i) {
      onboard->Pump(5);
      if (auto f = onboard->TakeFrame()) return f->first;
    }
    return 0u;
  };
  const auto answered = [&sim] {
    for (int i = 0; i < 20; ++i) {
      sim.Pump(5);
      if (sim.TakeCommand()) return true;
    }
    return false;
  };
  // WHEN a frame goes at 0.5 s and is taken, but its answer comes back only once the
  // simulation is at 1.5 s (it sent a frame then), and another frame goes at 2.5 s
  send(0.5);
  const std::uint32_t first = take_frame();
  ASSERT_EQ(first, 1u);
  send(1.5);
  CommandMsg answer;
  answer.ack_seq = first;
  onboard->SendCommand(answer);
  const bool first_answered = answered();
  send(2.5);
  answer.ack_seq = take_frame();
  onboard->SendCommand(answer);
  // THEN the frame sent in the outage never arrived, nor did the answer that came in it; the
  // last one went and came back
  EXPECT_FALSE(first_answered);
  EXPECT_EQ(answer.ack_seq, 3u);
  EXPECT_TRUE(answered());
  EXPECT_EQ(sim.stats().uplink.in_outage, 1u);
  EXPECT_EQ(sim.stats().downlink.in_outage, 1u);
  EXPECT_EQ(onboard->counters().frames_lost, 1u);
}

TEST(FuzzTest, ReSignedGarbageDownTheStreamIsRefusedAndJunkClosesIt) {
  Pair link;
  Rng rng = Rng::ForStream(2027, "fuzz.stream");
  auto valid = ValidMessages();
  valid.erase(valid.begin() + 4);  // a Bye is the simulation's to send: it ends the link
  int sent = 0;
  for (int i = 0; i < 20'000; ++i) {
    std::vector<std::uint8_t> b = valid[rng.Bits() % valid.size()];
    // A valid header (the stream stays in step), a payload damaged and re-signed.
    for (std::size_t k = kHeaderBytes; k < b.size(); k += 1 + rng.Bits() % 16) b[k] = static_cast<std::uint8_t>(rng.Bits());
    Resign(b);
    link.sim.SendRawStream(b);
    ++sent;
    if (i % 64 == 0) link.Drain();
  }
  for (int i = 0; i < 50; ++i) link.Drain();
  EXPECT_FALSE(link.onboard->closed());
  EXPECT_GT(link.onboard->counters().rejected, static_cast<std::uint32_t>(sent / 2));
  // Junk with no header: there is no telling where a message starts, so the link is closed.
  std::vector<std::uint8_t> junk(4096);
  for (auto& x : junk) x = static_cast<std::uint8_t>(rng.Bits());
  link.sim.SendRawStream(junk);
  for (int i = 0; i < 100 && !link.onboard->closed(); ++i) link.onboard->Pump(10);
  EXPECT_TRUE(link.onboard->closed());
}

TEST(FuzzTest, TheDecoderTakesAHundredThousandHostileMessagesOfEveryLength) {
  Rng rng = Rng::ForStream(2028, "fuzz.decode");
  const auto valid = ValidMessages();
  int unsigned_taken = 0, resigned_taken = 0;
  for (int i = 0; i < 100'000; ++i) {
    std::uint64_t kind = 0;
    const auto b = Hostile(rng, valid, &kind);
    const bool undamaged = std::find(valid.begin(), valid.end(), b) != valid.end();
    if (!Decode(b, kMaxStreamPayloadBytes).packet || undamaged) continue;
    (kind <= 1 ? unsigned_taken : resigned_taken)++;
  }
  // Without a valid checksum nothing damaged passes (CRC-32 misses one in 4e9). Re-signed, a
  // damage to a number or a pixel is a valid message: the sequence and payload checks are
  // what is left (the endpoints' tests above).
  EXPECT_EQ(unsigned_taken, 0);
  EXPECT_GT(resigned_taken, 0);
}

}  // namespace
}  // namespace heli::link
