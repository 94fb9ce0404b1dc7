#include "link/endpoints.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace heli::link {
namespace {

int MsUntil(double wall_s) { return std::max(0, static_cast<int>(std::ceil((wall_s - WallSeconds()) * 1e3))); }

// The faults one channel gets: datagrams all but outages in lockstep (the retries mask them);
// the stream none in lockstep (TCP is reliable and a lost field cannot be asked for again).
FaultInjector Injector(const LinkParams& p, LinkMode mode, std::uint64_t seed, const char* stream, bool datagram,
                       bool fields = false) {
  const bool realtime = mode == LinkMode::kRealtime;
  const LinkFaultParams faults = realtime || datagram ? p.faults : LinkFaultParams{};
  return FaultInjector(faults, Rng::ForStream(seed, stream), datagram, realtime, fields);
}

}  // namespace

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

SimLink::SimLink(const LinkParams& params, LinkMode mode, std::uint64_t seed, const Endpoint& listen)
    : params_(params),
      mode_(mode),
      listener_(listen),
      udp_([&listen] {
        Endpoint any = listen;
        any.addr.sin_port = 0;
        return any;
      }()),
      uplink_(Injector(params, mode, seed, "link.uplink", true)),
      uplink_stream_(Injector(params, mode, seed, "link.uplink_stream", false, /*fields=*/true)),
      downlink_(Injector(params, mode, seed, "link.downlink", true)),
      downlink_stream_(Injector(params, mode, seed, "link.downlink_stream", false)) {}

HelloAck SimLink::Connect(Hello hello, const std::function<void()>& still_coming) {
  const double deadline_s = WallSeconds() + params_.connect_timeout_s;
  while (!stream_) {
    if (still_coming) still_coming();
    stream_ = listener_.Accept(std::min(100, MsUntil(deadline_s)));
    if (!stream_ && WallSeconds() >= deadline_s) {
      throw LinkError("no on-board computer connected to " + listening().ToString() + " within " +
                      std::to_string(params_.connect_timeout_s) + " s");
    }
  }
  hello.udp_port = ntohs(udp_.local().addr.sin_port);
  stream_->Send(Encode(next_stream_seq_++, hello));
  while (!hello_ack_) {
    if (still_coming) still_coming();
    if (closed_) throw LinkError("the on-board computer closed the link before answering its hello");
    if (WallSeconds() >= deadline_s) throw LinkError("the on-board computer did not answer its hello");
    Pump(std::min(100, MsUntil(deadline_s)));
  }
  onboard_udp_ = stream_->peer();
  onboard_udp_.addr.sin_port = htons(hello_ack_->udp_port);
  return *hello_ack_;
}

void SimLink::SendDatagram(std::vector<std::uint8_t> bytes, double sim_s) {
  sim_s_ = std::max(sim_s_, sim_s);
  uplink_.Offer(std::move(bytes), sim_s, WallSeconds());
  Release(WallSeconds());
}

void SimLink::SendStream(std::vector<std::uint8_t> bytes, double sim_s) {
  sim_s_ = std::max(sim_s_, sim_s);
  uplink_stream_.Offer(std::move(bytes), sim_s, WallSeconds());
  Release(WallSeconds());
}

void SimLink::SendField(const FieldMsg& field, double sim_s) {
  ++stats_.fields_sent;
  SendStream(Encode(next_stream_seq_++, field), sim_s);
}

std::uint32_t SimLink::NextFrame(const SensorFrame& frame) {
  const std::uint32_t seq = next_seq_++;
  if (frame.control) control_sent_s_[seq] = WallSeconds();
  if (control_sent_s_.size() > kMaxQueued) {  // an on-board computer that has stopped answering
    control_sent_s_.erase(control_sent_s_.begin());
    ++stats_.commands_missing;
  }
  ++stats_.frames_sent;
  return seq;
}

void SimLink::SendFrame(const SensorFrame& frame, double sim_s) {
  SendDatagram(Encode(NextFrame(frame), frame), sim_s);
}

CommandMsg SimLink::Exchange(const SensorFrame& frame, double sim_s) {
  const std::uint32_t seq = NextFrame(frame);
  const std::vector<std::uint8_t> bytes = Encode(seq, frame);
  for (int attempt = 0; attempt < params_.lockstep_retries; ++attempt) {
    if (attempt > 0) ++stats_.frames_resent;
    SendDatagram(bytes, sim_s);
    const double deadline_s = WallSeconds() + params_.lockstep_timeout_ms * 1e-3;
    do {
      Pump(MsUntil(deadline_s));
      if (closed_) throw LinkError("the on-board computer closed the link");
      while (!commands_.empty()) {
        CommandMsg answer = std::move(commands_.front());
        commands_.pop_front();
        if (answer.ack_seq == seq) return answer;
      }
    } while (WallSeconds() < deadline_s);
  }
  throw LinkError("the on-board computer did not answer frame " + std::to_string(seq) + " (t = " +
                  std::to_string(sim_s) + " s), sent " + std::to_string(params_.lockstep_retries) + " times");
}

int SimLink::WaitMs(int timeout_ms) const {
  int wait = timeout_ms;
  for (const FaultInjector* f : {&uplink_, &uplink_stream_, &downlink_, &downlink_stream_}) {
    if (const auto at = f->NextRelease()) wait = std::min(wait, MsUntil(*at));
  }
  return wait;
}

void SimLink::Pump(int timeout_ms) {
  const double now_s = WallSeconds();
  Release(now_s);
  std::vector<int> fds = {udp_.fd()};
  if (stream_ && !closed_) fds.push_back(stream_->fd());
  if (!WaitReadable(fds, WaitMs(timeout_ms))) {
    Release(WallSeconds());
    return;
  }
  Endpoint from;
  while (auto datagram = udp_.Receive(0, from)) {
    if (!(from == onboard_udp_)) {  // only the on-board computer's port is heard
      ++stats_.rejected;
      continue;
    }
    downlink_.Offer(std::move(*datagram), sim_s_, WallSeconds());
  }
  if (stream_ && !closed_) {
    std::vector<std::uint8_t> bytes;
    if (!stream_->Read(0, bytes)) closed_ = true;
    reader_.Feed(bytes);
    while (auto message = reader_.Next()) downlink_stream_.Offer(std::move(*message), sim_s_, WallSeconds());
    if (reader_.broken()) {
      ++stats_.rejected;
      closed_ = true;
    }
  }
  Release(WallSeconds());
}

void SimLink::Release(double wall_s) {
  for (auto& bytes : uplink_.Due(wall_s)) udp_.SendTo(onboard_udp_, bytes);
  for (auto& bytes : uplink_stream_.Due(wall_s)) {
    if (stream_ && !closed_) stream_->Send(bytes);
  }
  for (auto& bytes : downlink_.Due(wall_s)) TakeDatagram(bytes);
  for (auto& bytes : downlink_stream_.Due(wall_s)) {
    const DecodeResult r = Decode(bytes, kMaxStreamPayloadBytes);
    if (r.packet) {
      TakeStream(*r.packet);
    } else {
      ++stats_.rejected;
    }
  }
}

void SimLink::TakeDatagram(std::span<const std::uint8_t> bytes) {
  DecodeResult r = Decode(bytes, kMaxDatagramBytes);
  CommandMsg* answer = r.packet ? std::get_if<CommandMsg>(&r.packet->message) : nullptr;
  if (!answer) {
    ++stats_.rejected;
    return;
  }
  if (answer->ack_seq >= next_seq_) {  // no such frame was sent
    ++stats_.rejected;
    return;
  }
  if (latest_answered_ && answer->ack_seq <= *latest_answered_) {
    ++stats_.commands_stale;
    return;
  }
  latest_answered_ = answer->ack_seq;
  ++stats_.commands;
  onboard_ = answer->counters;
  const double now_s = WallSeconds();
  if (const auto it = control_sent_s_.find(answer->ack_seq); it != control_sent_s_.end()) {
    stats_.latency_ms.push_back((now_s - it->second) * 1e3);
    if (std::next(it) != control_sent_s_.end()) ++stats_.commands_late;  // a later cycle was already asked for
  }
  // The cycles asked for before this one and not answered never will be (the answer to a
  // frame goes before the next frame is taken).
  for (auto it = control_sent_s_.begin(); it != control_sent_s_.end() && it->first <= answer->ack_seq;) {
    if (it->first < answer->ack_seq) ++stats_.commands_missing;
    it = control_sent_s_.erase(it);
  }
  commands_.push_back(std::move(*answer));
  if (commands_.size() > kMaxQueued) commands_.pop_front();
}

void SimLink::TakeStream(const Packet& packet) {
  if (const auto* cycle = std::get_if<VisionCycleMsg>(&packet.message)) {
    // Of a field sent, and after the last one's (the on-board computer takes them in order).
    if (cycle->field_seq > stats_.fields_sent || cycle->field_seq <= last_vision_field_) {
      ++stats_.rejected;
      return;
    }
    last_vision_field_ = cycle->field_seq;
    ++stats_.vision_cycles;
    vision_cycles_.push_back(*cycle);
    if (vision_cycles_.size() > kMaxQueued) {
      vision_cycles_.pop_front();
      ++stats_.rejected;
    }
  } else if (const auto* ack = std::get_if<HelloAck>(&packet.message); ack && !hello_ack_) {
    hello_ack_ = *ack;
  } else {
    ++stats_.rejected;
  }
}

std::optional<CommandMsg> SimLink::TakeCommand() {
  if (commands_.empty()) return std::nullopt;
  CommandMsg newest = std::move(commands_.back());
  commands_.clear();
  return newest;
}

std::optional<VisionCycleMsg> SimLink::TakeVisionCycle() {
  if (vision_cycles_.empty()) return std::nullopt;
  VisionCycleMsg cycle = std::move(vision_cycles_.front());
  vision_cycles_.pop_front();
  return cycle;
}

std::optional<VisionCycleMsg> SimLink::WaitVisionCycle(int timeout_ms) {
  const double deadline_s = WallSeconds() + timeout_ms * 1e-3;
  while (vision_cycles_.empty()) {
    if (closed_) throw LinkError("the on-board computer closed the link");
    if (WallSeconds() >= deadline_s) return std::nullopt;
    Pump(MsUntil(deadline_s));
  }
  return TakeVisionCycle();
}

void SimLink::Bye() {
  if (!stream_ || closed_) return;
  try {
    stream_->Send(Encode(next_stream_seq_++, link::Bye{}));
  } catch (const LinkError&) {  // it has gone already
  }
}

const SimLinkStats& SimLink::stats() const {
  stats_.uplink = uplink_.counters();
  stats_.downlink = downlink_.counters();
  for (const FaultInjector* f : {&uplink_stream_, &downlink_stream_}) {
    FaultCounters& into = f == &uplink_stream_ ? stats_.uplink : stats_.downlink;
    into.offered += f->counters().offered, into.lost += f->counters().lost;
    into.duplicated += f->counters().duplicated, into.in_outage += f->counters().in_outage;
  }
  return stats_;
}

OnboardLink::OnboardLink(const Endpoint& sim, int timeout_ms)
    : stream_(TcpStream::Connect(sim, timeout_ms)), udp_([this] {
        Endpoint local = stream_.local();
        local.addr.sin_port = 0;
        return local;
      }()) {
  const double deadline_s = WallSeconds() + timeout_ms * 1e-3;
  while (sim_udp_.addr.sin_port == 0) {
    if (closed_) throw LinkError("the simulation closed the link before its hello");
    if (WallSeconds() >= deadline_s) throw LinkError("no hello from the simulation at " + sim.ToString());
    Pump(MsUntil(deadline_s));
  }
}

void OnboardLink::SendHelloAck(const std::string& software) {
  stream_.Send(Encode(next_seq_++, HelloAck{ntohs(udp_.local().addr.sin_port), software}));
}

void OnboardLink::Pump(int timeout_ms) {
  const int fds[] = {udp_.fd(), stream_.fd()};
  if (closed_ || !WaitReadable(fds, timeout_ms)) return;
  Endpoint from;
  while (auto datagram = udp_.Receive(0, from)) TakeDatagram(*datagram, from);
  std::vector<std::uint8_t> bytes;
  if (!stream_.Read(0, bytes)) closed_ = true;
  reader_.Feed(bytes);
  while (auto message = reader_.Next()) {
    DecodeResult r = Decode(*message, kMaxStreamPayloadBytes);
    if (r.packet) {
      TakeStream(std::move(*r.packet));
    } else {
      ++counters_.rejected;
    }
  }
  if (reader_.broken()) {  // no telling where the next message starts: the link is gone
    ++counters_.rejected;
    closed_ = true;
  }
}

void OnboardLink::TakeDatagram(std::span<const std::uint8_t> bytes, const Endpoint& from) {
  DecodeResult r = from == sim_udp_ ? Decode(bytes, kMaxDatagramBytes) : DecodeResult{};
  auto* frame = r.packet ? std::get_if<SensorFrame>(&r.packet->message) : nullptr;
  if (!frame) {
    ++counters_.rejected;
    return;
  }
  const std::uint32_t seq = r.packet->seq;
  const std::uint32_t last = last_frame_.value_or(0);
  if (seq > last && seq - last > kMaxSeqJump) {
    ++counters_.rejected;
    return;
  }
  if (last_frame_ && seq <= *last_frame_) {
    // A repeat: its answer was lost (lockstep sends a frame again until it is answered).
    if (seq == last_answer_seq_ && !last_answer_.empty()) udp_.SendTo(sim_udp_, last_answer_);
    ++counters_.frames_stale;
    return;
  }
  counters_.frames_lost += seq - (last_frame_ ? *last_frame_ : 0) - 1;
  last_frame_ = seq;
  ++counters_.frames;
  frames_.emplace_back(seq, std::move(*frame));
  if (frames_.size() > kMaxQueued) {
    frames_.pop_front();
    ++counters_.frames_lost;
  }
}

void OnboardLink::TakeStream(Packet packet) {
  if (auto* field = std::get_if<FieldMsg>(&packet.message)) {
    const std::uint32_t last = last_field_.value_or(0);
    if (field->field_seq <= last || field->field_seq - last > kMaxSeqJump) {
      ++counters_.rejected;  // a field already taken or given up, or a number not believed
      return;
    }
    ++counters_.fields;
    fields_[field->field_seq] = std::move(*field);
    constexpr std::size_t kMaxFieldsHeld = 4;  // a slow vision cycle does not make the queue grow
    while (fields_.size() > kMaxFieldsHeld) {
      last_field_ = fields_.begin()->first;
      fields_.erase(fields_.begin());
      ++counters_.fields_missed;
    }
  } else if (auto* hello = std::get_if<Hello>(&packet.message); hello && sim_udp_.addr.sin_port == 0) {
    hello_ = std::move(*hello);
    sim_udp_ = stream_.peer();
    sim_udp_.addr.sin_port = htons(hello_.udp_port);
  } else if (std::holds_alternative<Bye>(packet.message)) {
    closed_ = true;
  } else {
    ++counters_.rejected;
  }
}

std::optional<std::pair<std::uint32_t, SensorFrame>> OnboardLink::TakeFrame() {
  if (frames_.empty()) return std::nullopt;
  auto frame = std::move(frames_.front());
  frames_.pop_front();
  return frame;
}

std::optional<FieldMsg> OnboardLink::TakeField(std::uint32_t field_seq) {
  const auto it = fields_.find(field_seq);
  if (it == fields_.end()) return std::nullopt;
  FieldMsg field = std::move(it->second);
  for (auto old = fields_.begin(); old != fields_.end() && old->first < field_seq;) {
    ++counters_.fields_missed;
    old = fields_.erase(old);
  }
  fields_.erase(field_seq);
  last_field_ = field_seq;
  return field;
}

std::optional<FieldMsg> OnboardLink::TakeNewestField() {
  if (fields_.empty()) return std::nullopt;
  return TakeField(fields_.rbegin()->first);
}

void OnboardLink::SendCommand(CommandMsg command) {
  command.counters = counters_;
  last_answer_seq_ = command.ack_seq;
  last_answer_ = Encode(next_seq_++, command);
  udp_.SendTo(sim_udp_, last_answer_);
}

void OnboardLink::SendVisionCycle(const VisionCycleMsg& cycle) { stream_.Send(Encode(next_seq_++, cycle)); }

}  // namespace heli::link
