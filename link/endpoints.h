#pragma once
// The link's two ends. The simulation side listens (loopback unless another address is named),
// the on-board side connects; the stream carries the hello, fields and vision cycles, the
// datagrams sensor frames and commands. Every packet is decoded with the checks of wire.h;
// what is refused is counted, never trusted. docs/protocol.md says what each side does.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "link/faults.h"
#include "link/net.h"
#include "link/wire.h"

namespace heli::link {

/// Wall-clock seconds on a monotonic clock (for delays and latencies, never for results).
double WallSeconds();

/// The simulation side's record of the link.
struct SimLinkStats {
  std::uint64_t frames_sent{0}, frames_resent{0}, fields_sent{0};
  std::uint64_t commands{0};          ///< answers taken
  std::uint64_t commands_stale{0};    ///< repeats, or answers to a frame older than the latest answered
  std::uint64_t commands_missing{0};  ///< controller cycles whose answer did not come before a later cycle's
  std::uint64_t commands_late{0};     ///< answered after the next controller cycle was asked for
  std::uint64_t vision_cycles{0};
  std::uint64_t rejected{0};          ///< malformed, corrupt, foreign or unexpected packets
  std::vector<double> latency_ms;     ///< frame sent -> its answer taken, per answered controller cycle
  FaultCounters uplink, downlink;     ///< what the fault injector did
};

/// What either side keeps of messages it has not handed on yet: a peer sending faster than it
/// is read loses its oldest, counted, and never makes a queue grow without bound.
inline constexpr std::size_t kMaxQueued = 256;
/// A sequence number further ahead than this of the last one taken is not believed (a damaged
/// or hostile message would otherwise make every honest one after it look old): 20 s of frames.
inline constexpr std::uint32_t kMaxSeqJump = 1000;

class SimLink {
 public:
  /// Listens on `listen` (port 0: any free one) for the stream and takes datagrams beside it.
  SimLink(const LinkParams& params, LinkMode mode, std::uint64_t seed, const Endpoint& listen);
  Endpoint listening() const { return listener_.local(); }

  /// Waits for the on-board computer, sends it `hello` and takes its answer. LinkError when
  /// none connects or answers within the connect timeout, or when `still_coming` (called
  /// while waiting) throws it: e.g. the child process that was to connect has ended.
  HelloAck Connect(Hello hello, const std::function<void()>& still_coming = {});

  /// Sends a field (stream) at simulated time `sim_s`.
  void SendField(const FieldMsg& field, double sim_s);
  /// Real time: sends a frame and goes on. Its answer comes through TakeCommand.
  void SendFrame(const SensorFrame& frame, double sim_s);
  /// Lockstep: sends a frame and waits for its answer, sending it again while none comes.
  /// LinkError once it has been sent lockstep_retries times unanswered.
  CommandMsg Exchange(const SensorFrame& frame, double sim_s);
  /// Releases delayed messages and takes what has arrived, waiting up to `timeout_ms`.
  void Pump(int timeout_ms);
  /// The newest answer not taken yet (real time; older ones are counted stale).
  std::optional<CommandMsg> TakeCommand();
  /// The oldest vision cycle not taken yet.
  std::optional<VisionCycleMsg> TakeVisionCycle();
  /// Waits (pumping) up to `timeout_ms` for a vision cycle. LinkError when the stream closes.
  std::optional<VisionCycleMsg> WaitVisionCycle(int timeout_ms);
  /// Tells the on-board computer the run is over.
  void Bye();
  /// Bytes as they are, to the on-board computer's datagram port or down the stream (tests:
  /// what a broken or hostile simulation would send).
  void SendRawDatagram(std::span<const std::uint8_t> bytes) { udp_.SendTo(onboard_udp_, bytes); }
  void SendRawStream(std::span<const std::uint8_t> bytes) { stream_->Send(bytes); }

  const SimLinkStats& stats() const;
  const OnboardCounters& onboard() const { return onboard_; }

 private:
  /// A new frame's sequence number, its controller cycle (if it asks for one) awaiting an answer.
  std::uint32_t NextFrame(const SensorFrame& frame);
  void SendDatagram(std::vector<std::uint8_t> bytes, double sim_s);
  void SendStream(std::vector<std::uint8_t> bytes, double sim_s);
  void Release(double wall_s);
  void TakeDatagram(std::span<const std::uint8_t> bytes);
  void TakeStream(const Packet& packet);
  int WaitMs(int timeout_ms) const;

  LinkParams params_;
  LinkMode mode_;
  TcpListener listener_;
  UdpSocket udp_;
  std::optional<TcpStream> stream_;
  Endpoint onboard_udp_;
  StreamReader reader_{kMaxStreamPayloadBytes};
  FaultInjector uplink_, uplink_stream_, downlink_, downlink_stream_;
  std::uint32_t next_seq_{1}, next_stream_seq_{1};
  std::optional<std::uint32_t> latest_answered_;
  std::uint32_t last_vision_field_{0};  ///< the field of the latest vision cycle taken
  double sim_s_{0};  ///< the simulated time of the latest message sent: when what arrives arrives
  std::map<std::uint32_t, double> control_sent_s_;  ///< controller cycles asked for, not yet answered: when
  std::deque<CommandMsg> commands_;
  std::deque<VisionCycleMsg> vision_cycles_;
  std::optional<HelloAck> hello_ack_;
  OnboardCounters onboard_;
  mutable SimLinkStats stats_;
  bool closed_{false};
};

/// The on-board side.
class OnboardLink {
 public:
  /// Connects to the simulation at `sim` and waits for its hello.
  OnboardLink(const Endpoint& sim, int timeout_ms);
  const Hello& hello() const { return hello_; }
  /// Answers the hello with the datagram port.
  void SendHelloAck(const std::string& software);

  /// Takes what has arrived, waiting up to `timeout_ms`.
  void Pump(int timeout_ms);
  /// The next frame in sequence order (a gap counted lost, a repeat answered again).
  std::optional<std::pair<std::uint32_t, SensorFrame>> TakeFrame();
  /// A field that has arrived, by its number (and the older ones dropped as missed).
  std::optional<FieldMsg> TakeField(std::uint32_t field_seq);
  /// The newest field that has arrived (real time), the older ones dropped as missed.
  std::optional<FieldMsg> TakeNewestField();
  /// Answers frame `command.ack_seq`.
  void SendCommand(CommandMsg command);
  void SendVisionCycle(const VisionCycleMsg& cycle);
  /// Bytes as they are, to the simulation's datagram port (tests).
  void SendRawDatagram(std::span<const std::uint8_t> bytes) { udp_.SendTo(sim_udp_, bytes); }
  /// The simulation said bye, or its stream closed or broke.
  bool closed() const { return closed_; }
  OnboardCounters& counters() { return counters_; }

 private:
  void TakeDatagram(std::span<const std::uint8_t> bytes, const Endpoint& from);
  void TakeStream(Packet packet);

  TcpStream stream_;
  UdpSocket udp_;
  Endpoint sim_udp_;
  Hello hello_;
  StreamReader reader_{kMaxStreamPayloadBytes};
  std::deque<std::pair<std::uint32_t, SensorFrame>> frames_;
  std::map<std::uint32_t, FieldMsg> fields_;
  std::optional<std::uint32_t> last_frame_;
  std::optional<std::uint32_t> last_field_;  ///< taken, or dropped as missed
  std::vector<std::uint8_t> last_answer_;    ///< sent again when its frame comes again
  std::uint32_t last_answer_seq_{0};
  std::uint32_t next_seq_{1};
  OnboardCounters counters_;
  bool closed_{false};
};

}  // namespace heli::link
