#include "link/wire.h"

#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace heli::link {
namespace {

static_assert(std::endian::native == std::endian::little, "the wire is little-endian, as this host must be");

constexpr std::array<std::uint8_t, 4> kMagic = {'H', 'H', 'I', 'L'};
constexpr std::size_t kCrcOffset = 16;

std::uint32_t Crc32(std::span<const std::uint8_t> header, std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, kHeaderBytes> h{};
  std::memcpy(h.data(), header.data(), kHeaderBytes);
  std::memset(h.data() + kCrcOffset, 0, 4);
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, h.data(), kHeaderBytes);
  crc = crc32(crc, payload.data(), static_cast<uInt>(payload.size()));
  return static_cast<std::uint32_t>(crc);
}

// Appends fixed-size little-endian fields.
class Out {
 public:
  template <class T>
    requires std::is_arithmetic_v<T>
  void Put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void Bool(bool b) { Put<std::uint8_t>(b ? 1 : 0); }
  void Bytes(std::span<const std::uint8_t> b) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + b.size());
    if (!b.empty()) std::memcpy(bytes_.data() + at, b.data(), b.size());
  }
  void Reserve(std::size_t n) { bytes_.reserve(n); }
  template <int N>
  void Vec(const Eigen::Matrix<double, N, 1>& v) {
    for (int i = 0; i < N; ++i) Put(v[i]);
  }
  template <int R, int C>
  void Mat(const Eigen::Matrix<double, R, C>& m) {
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < C; ++j) Put(m(i, j));
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Reads fixed-size fields; any read past the end, or a value out of its range, fails the
// whole message (ok() false), and later reads return zeros.
class In {
 public:
  explicit In(std::span<const std::uint8_t> b) : b_(b) {}
  template <class T>
    requires std::is_arithmetic_v<T>
  T Get() {
    T v{};
    if (!Need(sizeof(T))) return v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  bool Bool() {
    const auto v = Get<std::uint8_t>();
    Require(v <= 1);
    return v == 1;
  }
  /// A number that must be finite (NaN or infinity is a malformed message).
  double Finite() {
    const double v = Get<double>();
    Require(std::isfinite(v));
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> Vec() {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Finite();
    return v;
  }
  template <int R, int C>
  Eigen::Matrix<double, R, C> Mat() {
    Eigen::Matrix<double, R, C> m;
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < C; ++j) m(i, j) = Finite();
    return m;
  }
  std::span<const std::uint8_t> Bytes(std::size_t n) {
    if (!Need(n)) return {};
    auto s = b_.subspan(pos_, n);
    pos_ += n;
    return s;
  }
  /// A count of items of `item_bytes` each, no more than `max` nor than the bytes left hold.
  std::size_t Count(std::size_t count, std::size_t max, std::size_t item_bytes) {
    Require(count <= max && count * item_bytes <= b_.size() - pos_);
    return ok_ ? count : 0;
  }
  void Require(bool condition) { ok_ = ok_ && condition; }
  bool ok() const { return ok_; }
  bool AtEnd() const { return pos_ == b_.size(); }

 private:
  bool Need(std::size_t n) {
    Require(ok_ && n <= b_.size() - pos_);
    return ok_;
  }
  std::span<const std::uint8_t> b_;
  std::size_t pos_{0};
  bool ok_{true};
};

// Sizes of the fixed records, for the count checks.
constexpr std::size_t kImuBytes = 8 + 6 * 8 + 1, kAhrsBytes = 8 + 3 * 8 + 1, kAltimeterBytes = 8 + 8 + 1,
                      kServoBytes = 8 + 8 + 8 * 8 + 1;
constexpr std::size_t kFeatureBytes = 4 + 1 + 8 * 8;

void PutReference(Out& o, const WireReference& r) {
  for (double x : {r.north_m, r.east_m, r.height_m, r.psi, r.offset_north_m, r.offset_east_m}) o.Put(x);
  o.Bool(r.follow_target);
  o.Bool(r.fly);
}
WireReference GetReference(In& in) {
  WireReference r;
  r.north_m = in.Finite(), r.east_m = in.Finite(), r.height_m = in.Finite(), r.psi = in.Finite();
  r.offset_north_m = in.Finite(), r.offset_east_m = in.Finite();
  r.follow_target = in.Bool(), r.fly = in.Bool();
  return r;
}

void PutNav(Out& o, const NavEstimate& n) {
  o.Put(n.t_us), o.Put(n.available_us);
  o.Vec<2>(n.p_ne), o.Vec<2>(n.v_ne);
  for (double x : {n.height, n.height_rate, n.psi, n.psi_rate}) o.Put(x);
  o.Mat<8, 8>(n.covariance);
  o.Put<std::int32_t>(n.features_used), o.Put<std::int32_t>(n.features_tracked);
  o.Put(static_cast<std::uint8_t>(n.status));
  o.Bool(n.aided);
  o.Put<std::uint32_t>(n.sensor_faults);
  o.Put(n.hpl_m);  // infinite when there is no position
  o.Put(static_cast<std::uint8_t>(n.integrity));
  o.Put<std::uint32_t>(n.integrity_reasons);
  const TargetEstimate& t = n.target;
  o.Put(static_cast<std::uint8_t>(t.status));
  o.Vec<2>(t.p_ne_from_target), o.Vec<2>(t.v_ne_from_target), o.Vec<2>(t.v_target_ne);
  o.Mat<4, 4>(t.covariance);
  o.Put(t.score);
  o.Put(t.hpl_m);
  o.Put(static_cast<std::uint8_t>(t.integrity));
  o.Put<std::uint32_t>(t.integrity_reasons);
}
NavEstimate GetNav(In& in) {
  NavEstimate n;
  n.t_us = in.Get<TimeUs>(), n.available_us = in.Get<TimeUs>();
  n.p_ne = in.Vec<2>(), n.v_ne = in.Vec<2>();
  n.height = in.Finite(), n.height_rate = in.Finite(), n.psi = in.Finite(), n.psi_rate = in.Finite();
  n.covariance = in.Mat<8, 8>();
  n.features_used = in.Get<std::int32_t>(), n.features_tracked = in.Get<std::int32_t>();
  const auto status = in.Get<std::uint8_t>();
  in.Require(status <= static_cast<std::uint8_t>(NavStatus::kLost));
  n.status = static_cast<NavStatus>(status);
  n.aided = in.Bool();
  n.sensor_faults = in.Get<std::uint32_t>();
  in.Require(n.sensor_faults < (1u << kSensorFaultCount));
  n.hpl_m = in.Get<double>();
  in.Require(n.hpl_m >= 0);  // not NaN; infinite when there is no position
  const auto integrity = in.Get<std::uint8_t>();
  in.Require(integrity <= static_cast<std::uint8_t>(Integrity::kUnusable));
  n.integrity = static_cast<Integrity>(integrity);
  n.integrity_reasons = in.Get<std::uint32_t>();
  in.Require(n.integrity_reasons < (1u << kIntegrityReasonCount));
  const auto target = in.Get<std::uint8_t>();
  in.Require(target <= static_cast<std::uint8_t>(TargetStatus::kCoasting));
  n.target.status = static_cast<TargetStatus>(target);
  n.target.p_ne_from_target = in.Vec<2>(), n.target.v_ne_from_target = in.Vec<2>(), n.target.v_target_ne = in.Vec<2>();
  n.target.covariance = in.Mat<4, 4>();
  n.target.score = in.Finite();
  n.target.hpl_m = in.Get<double>();
  in.Require(n.target.hpl_m >= 0);
  const auto target_integrity = in.Get<std::uint8_t>();
  in.Require(target_integrity <= static_cast<std::uint8_t>(Integrity::kUnusable));
  n.target.integrity = static_cast<Integrity>(target_integrity);
  n.target.integrity_reasons = in.Get<std::uint32_t>();
  in.Require(n.target.integrity_reasons < (1u << kIntegrityReasonCount));
  return n;
}

void PutPayload(Out& o, const Hello& m) {
  o.Put(static_cast<std::uint8_t>(m.mode));
  o.Put(m.udp_port);
  o.Put(static_cast<std::uint32_t>(m.config_yaml.size()));
  o.Bytes({reinterpret_cast<const std::uint8_t*>(m.config_yaml.data()), m.config_yaml.size()});
  o.Put(static_cast<std::uint16_t>(m.design_point.size()));
  for (double x : m.design_point) o.Put(x);
}
void PutPayload(Out& o, const HelloAck& m) {
  o.Put(m.udp_port);
  o.Put(static_cast<std::uint16_t>(m.software.size()));
  o.Bytes({reinterpret_cast<const std::uint8_t*>(m.software.data()), m.software.size()});
}
void PutPayload(Out& o, const SensorFrame& m) {
  o.Put(m.t_us);
  o.Bool(m.control);
  o.Bool(m.field_seq.has_value());
  o.Put(m.field_seq.value_or(0));
  o.Put(m.field_t_us);
  PutReference(o, m.reference);
  o.Put(static_cast<std::uint8_t>(m.imu.size()));
  for (const ImuSample& s : m.imu) o.Put(s.t_us), o.Vec<3>(s.f_body), o.Vec<3>(s.omega_body), o.Bool(s.valid);
  o.Put(static_cast<std::uint8_t>(m.ahrs.size()));
  for (const AhrsSample& s : m.ahrs) o.Put(s.t_us), o.Put(s.phi), o.Put(s.theta), o.Put(s.psi), o.Bool(s.valid);
  o.Put(static_cast<std::uint8_t>(m.altimeter.size()));
  for (const AltimeterSample& s : m.altimeter) o.Put(s.t_us), o.Put(s.range), o.Bool(s.valid);
  o.Put(static_cast<std::uint8_t>(m.servo.size()));
  for (const ServoSample& s : m.servo) {
    o.Put(s.t_us), o.Vec<4>(s.command), o.Put(s.command_since_us), o.Vec<4>(s.position), o.Bool(s.valid);
  }
}
void PutPayload(Out& o, const FieldMsg& m) {
  o.Put(m.field_seq), o.Put(m.cycle_us), o.Put(m.image.exposure_start_us), o.Put(m.image.exposure_end_us);
  o.Put(static_cast<std::uint8_t>(m.image.parity));
  o.Put(static_cast<std::uint16_t>(m.image.width)), o.Put(static_cast<std::uint16_t>(m.image.height));
  for (int row = 0; row < m.image.height; ++row) {
    o.Bytes({m.image.pixels.data() + static_cast<std::size_t>(row) * m.image.stride, static_cast<std::size_t>(m.image.width)});
  }
}
void PutPayload(Out& o, const CommandMsg& m) {
  o.Put(m.ack_seq), o.Put(m.t_us);
  o.Bool(m.command.has_value());
  const Command c = m.command.value_or(Command{});
  o.Put(c.t_us);
  for (double x : {c.collective, c.lon_cyclic, c.lat_cyclic, c.pedal}) o.Put(x);
  PutNav(o, m.nav);
  const ControlStatus& s = m.status;
  o.Put(s.mode), o.Put(s.phase), o.Bool(s.position_model_running);
  o.Put(s.model_north_m), o.Put(s.model_east_m);
  for (double x : s.inner_model) o.Put(x);
  o.Put(s.servo_faults);
  const OnboardCounters& k = m.counters;
  for (std::uint32_t x : {k.frames, k.frames_lost, k.frames_stale, k.rejected, k.fields, k.fields_missed,
                          k.estimate_timeouts, k.vision_cycles}) {
    o.Put(x);
  }
}
void PutPayload(Out& o, const VisionCycleMsg& m) {
  o.Put(m.field_seq), o.Put(m.cycle_us);
  PutNav(o, m.nav);
  o.Put(static_cast<std::uint16_t>(m.features.size()));
  for (const WireFeature& f : m.features) {
    o.Put(f.id), o.Put(f.status);
    for (double x : {f.predicted_u_px, f.predicted_v_px, f.measured_u_px, f.measured_v_px, f.peak, f.second_peak,
                     f.nis, f.mean_nis}) {
      o.Put(x);
    }
  }
}
void PutPayload(Out&, const Bye&) {}

std::string GetText(In& in, std::size_t length, std::size_t max) {
  in.Require(length <= max);
  const auto bytes = in.Bytes(in.ok() ? length : 0);
  return {bytes.begin(), bytes.end()};
}

Hello GetHello(In& in) {
  Hello m;
  const auto mode = in.Get<std::uint8_t>();
  in.Require(mode <= static_cast<std::uint8_t>(LinkMode::kRealtime));
  m.mode = static_cast<LinkMode>(mode);
  m.udp_port = in.Get<std::uint16_t>();
  m.config_yaml = GetText(in, in.Get<std::uint32_t>(), kMaxConfigBytes);
  const std::size_t n = in.Count(in.Get<std::uint16_t>(), 64, 8);
  for (std::size_t i = 0; i < n; ++i) m.design_point.push_back(in.Finite());
  return m;
}
HelloAck GetHelloAck(In& in) {
  HelloAck m;
  m.udp_port = in.Get<std::uint16_t>();
  m.software = GetText(in, in.Get<std::uint16_t>(), 256);
  return m;
}
SensorFrame GetSensorFrame(In& in) {
  SensorFrame m;
  m.t_us = in.Get<TimeUs>();
  m.control = in.Bool();
  const bool has_field = in.Bool();
  const auto field_seq = in.Get<std::uint32_t>();
  if (has_field) m.field_seq = field_seq;
  m.field_t_us = in.Get<TimeUs>();
  m.reference = GetReference(in);
  const std::size_t n_imu = in.Count(in.Get<std::uint8_t>(), kMaxSamplesPerFrame, kImuBytes);
  for (std::size_t i = 0; i < n_imu; ++i) {
    ImuSample s;
    s.t_us = in.Get<TimeUs>(), s.f_body = in.Vec<3>(), s.omega_body = in.Vec<3>(), s.valid = in.Bool();
    m.imu.push_back(s);
  }
  const std::size_t n_ahrs = in.Count(in.Get<std::uint8_t>(), kMaxSamplesPerFrame, kAhrsBytes);
  for (std::size_t i = 0; i < n_ahrs; ++i) {
    AhrsSample s;
    s.t_us = in.Get<TimeUs>(), s.phi = in.Finite(), s.theta = in.Finite(), s.psi = in.Finite(), s.valid = in.Bool();
    m.ahrs.push_back(s);
  }
  const std::size_t n_alt = in.Count(in.Get<std::uint8_t>(), kMaxSamplesPerFrame, kAltimeterBytes);
  for (std::size_t i = 0; i < n_alt; ++i) {
    AltimeterSample s;
    s.t_us = in.Get<TimeUs>(), s.range = in.Finite(), s.valid = in.Bool();
    m.altimeter.push_back(s);
  }
  const std::size_t n_servo = in.Count(in.Get<std::uint8_t>(), kMaxSamplesPerFrame, kServoBytes);
  for (std::size_t i = 0; i < n_servo; ++i) {
    ServoSample s;
    s.t_us = in.Get<TimeUs>(), s.command = in.Vec<4>(), s.command_since_us = in.Get<TimeUs>();
    s.position = in.Vec<4>(), s.valid = in.Bool();
    m.servo.push_back(s);
  }
  return m;
}
FieldMsg GetField(In& in) {
  FieldMsg m;
  m.field_seq = in.Get<std::uint32_t>(), m.cycle_us = in.Get<TimeUs>();
  m.image.exposure_start_us = in.Get<TimeUs>(), m.image.exposure_end_us = in.Get<TimeUs>();
  const auto parity = in.Get<std::uint8_t>();
  in.Require(parity <= 1 && m.image.exposure_start_us <= m.image.exposure_end_us);
  m.image.parity = static_cast<FieldParity>(parity);
  const int width = in.Get<std::uint16_t>(), height = in.Get<std::uint16_t>();
  // 0 x 0: the camera delivered nothing for this cycle (the vision sensor coasts).
  in.Require((width > 0) == (height > 0) && width <= 2048 && height <= 2048);
  const std::size_t n = in.ok() ? static_cast<std::size_t>(width) * height : 0;
  const auto pixels = in.Bytes(n);
  if (!in.ok()) return m;
  m.image.width = m.image.stride = width;
  m.image.height = height;
  m.image.pixels.assign(pixels.begin(), pixels.end());
  return m;
}
CommandMsg GetCommand(In& in) {
  CommandMsg m;
  m.ack_seq = in.Get<std::uint32_t>(), m.t_us = in.Get<TimeUs>();
  const bool has_command = in.Bool();
  Command c;
  c.t_us = in.Get<TimeUs>();
  c.collective = in.Finite(), c.lon_cyclic = in.Finite(), c.lat_cyclic = in.Finite(), c.pedal = in.Finite();
  if (has_command) m.command = c;
  m.nav = GetNav(in);
  ControlStatus& s = m.status;
  s.mode = in.Get<std::uint8_t>(), s.phase = in.Get<std::uint8_t>();
  in.Require(s.mode <= 1 && (s.phase <= 3 || s.phase == 255));
  s.position_model_running = in.Bool();
  s.model_north_m = in.Finite(), s.model_east_m = in.Finite();
  for (double& x : s.inner_model) x = in.Finite();
  s.servo_faults = in.Get<std::uint32_t>();
  in.Require(s.servo_faults < (1u << kSensorFaultCount));
  OnboardCounters& k = m.counters;
  for (std::uint32_t* x : {&k.frames, &k.frames_lost, &k.frames_stale, &k.rejected, &k.fields, &k.fields_missed,
                           &k.estimate_timeouts, &k.vision_cycles}) {
    *x = in.Get<std::uint32_t>();
  }
  return m;
}
VisionCycleMsg GetVisionCycle(In& in) {
  VisionCycleMsg m;
  m.field_seq = in.Get<std::uint32_t>(), m.cycle_us = in.Get<TimeUs>();
  m.nav = GetNav(in);
  const std::size_t n = in.Count(in.Get<std::uint16_t>(), kMaxFeatures, kFeatureBytes);
  for (std::size_t i = 0; i < n; ++i) {
    WireFeature f;
    f.id = in.Get<std::int32_t>(), f.status = in.Get<std::uint8_t>();
    in.Require(f.status <= 4);  // vision::FeatureStatus: new, tracked, missed, dropped, recalled
    f.predicted_u_px = in.Finite(), f.predicted_v_px = in.Finite();
    f.measured_u_px = in.Finite(), f.measured_v_px = in.Finite();
    f.peak = in.Finite(), f.second_peak = in.Finite(), f.nis = in.Finite(), f.mean_nis = in.Finite();
    m.features.push_back(f);
  }
  return m;
}

std::optional<Message> GetPayload(MessageType type, In& in) {
  switch (type) {
    case MessageType::kHello: return GetHello(in);
    case MessageType::kHelloAck: return GetHelloAck(in);
    case MessageType::kSensorFrame: return GetSensorFrame(in);
    case MessageType::kField: return GetField(in);
    case MessageType::kCommand: return GetCommand(in);
    case MessageType::kVisionCycle: return GetVisionCycle(in);
    case MessageType::kBye: return Bye{};
  }
  return std::nullopt;
}

template <class T>
T Read(std::span<const std::uint8_t> b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

}  // namespace

const char* DecodeErrorName(DecodeError e) {
  switch (e) {
    case DecodeError::kShort: return "short";
    case DecodeError::kMagic: return "not heli-hil";
    case DecodeError::kVersion: return "other protocol version";
    case DecodeError::kType: return "unknown type";
    case DecodeError::kLength: return "length";
    case DecodeError::kChecksum: return "checksum";
    case DecodeError::kPayload: return "malformed payload";
  }
  return "?";
}

namespace {

template <class M>
std::vector<std::uint8_t> EncodeAs(std::uint32_t seq, MessageType type, const M& message, std::size_t payload_hint) {
  Out o;
  o.Reserve(kHeaderBytes + payload_hint);
  o.Bytes(kMagic);
  o.Put(kProtocolVersion);
  o.Put(static_cast<std::uint16_t>(type));
  o.Put(seq);
  o.Put<std::uint32_t>(0);  // payload size, below
  o.Put<std::uint32_t>(0);  // CRC, below
  PutPayload(o, message);
  std::vector<std::uint8_t>& bytes = o.bytes();
  const auto payload_bytes = static_cast<std::uint32_t>(bytes.size() - kHeaderBytes);
  std::memcpy(bytes.data() + 12, &payload_bytes, 4);
  const std::uint32_t crc = Crc32(bytes, std::span(bytes).subspan(kHeaderBytes));
  std::memcpy(bytes.data() + kCrcOffset, &crc, 4);
  return std::move(bytes);
}

}  // namespace

std::vector<std::uint8_t> Encode(std::uint32_t seq, const Message& message) {
  return std::visit(
      [seq, &message](const auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, FieldMsg>) return Encode(seq, m);
        // MessageType follows the variant's order.
        return EncodeAs(seq, static_cast<MessageType>(message.index() + 1), m, 1024);
      },
      message);
}

std::vector<std::uint8_t> Encode(std::uint32_t seq, const FieldMsg& field) {
  return EncodeAs(seq, MessageType::kField, field, 64 + field.image.pixels.size());
}

HeaderCheck CheckHeader(std::span<const std::uint8_t> header, std::size_t max_payload_bytes) {
  if (header.size() < kHeaderBytes) return {std::nullopt, DecodeError::kShort};
  if (!std::equal(kMagic.begin(), kMagic.end(), header.begin())) return {std::nullopt, DecodeError::kMagic};
  if (Read<std::uint16_t>(header, 4) != kProtocolVersion) return {std::nullopt, DecodeError::kVersion};
  const auto type = Read<std::uint16_t>(header, 6);
  if (type < 1 || type > std::variant_size_v<Message>) return {std::nullopt, DecodeError::kType};
  const auto payload_bytes = Read<std::uint32_t>(header, 12);
  if (payload_bytes > max_payload_bytes) return {std::nullopt, DecodeError::kLength};
  return {payload_bytes, DecodeError::kShort};
}

DecodeResult Decode(std::span<const std::uint8_t> bytes, std::size_t max_payload_bytes) {
  const HeaderCheck header = CheckHeader(bytes, max_payload_bytes);
  if (!header.payload_bytes) return {std::nullopt, header.error};
  if (bytes.size() != kHeaderBytes + *header.payload_bytes) return {std::nullopt, DecodeError::kLength};
  const auto payload = bytes.subspan(kHeaderBytes);
  if (Crc32(bytes, payload) != Read<std::uint32_t>(bytes, kCrcOffset)) return {std::nullopt, DecodeError::kChecksum};
  In in(payload);
  std::optional<Message> message = GetPayload(static_cast<MessageType>(Read<std::uint16_t>(bytes, 6)), in);
  if (!message || !in.ok() || !in.AtEnd()) return {std::nullopt, DecodeError::kPayload};
  return {Packet{Read<std::uint32_t>(bytes, 8), std::move(*message)}, DecodeError::kShort};
}

}  // namespace heli::link
