#pragma once
// The heli-hil link protocol (docs/protocol.md): the messages between the simulation computer
// (helicopter model, view simulation) and the on-board computer (vision sensor, controller),
// and their byte layout. Every message is a 20-byte header and a payload, little-endian:
//
//   magic "HHIL" | version u16 | type u16 | seq u32 | payload bytes u32 | CRC-32 u32
//
// The CRC (zlib's, IEEE 802.3) covers the header with its CRC field zeroed, then the payload.
// Decoding checks everything before it trusts anything: a short, oversized, foreign,
// other-version, corrupt or ill-formed message is an error, never a crash and never an
// allocation larger than the message itself.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "core/signals.h"

namespace heli::link {

// 2: NavEstimate carries sensor_faults; 3: a field may be empty (0 x 0: none delivered), more fault
// bits, servo position samples and the controller's servo faults; 4: NavEstimate carries its
// integrity (protection level, status, reasons); 5: the moving target's integrity, the photometric
// reason bit; 6: the out-of-range reason bit
inline constexpr std::uint16_t kProtocolVersion = 6;
inline constexpr std::size_t kHeaderBytes = 20;
/// The largest datagram (sensor frames, commands): below a 9000-byte jumbo frame.
inline constexpr std::size_t kMaxDatagramBytes = 8192;
/// The largest stream message (a field of up to 2048 x 2048 pixels, with its header).
inline constexpr std::size_t kMaxStreamPayloadBytes = 2048 * 2048 + 64;
/// Samples of one kind in one sensor frame (more are sent in further frames).
inline constexpr std::size_t kMaxSamplesPerFrame = 32;
/// Features reported in one vision cycle.
inline constexpr std::size_t kMaxFeatures = 1024;
/// The on-board configuration text in a hello.
inline constexpr std::size_t kMaxConfigBytes = 1 << 20;

enum class MessageType : std::uint16_t {
  kHello = 1,        ///< stream, sim -> on-board: the mode and the on-board configuration
  kHelloAck = 2,     ///< stream, on-board -> sim: its datagram port
  kSensorFrame = 3,  ///< datagram, sim -> on-board: samples, the reference, cycle requests
  kField = 4,        ///< stream, sim -> on-board: a camera field
  kCommand = 5,      ///< datagram, on-board -> sim: a frame's answer (the command, the estimate)
  kVisionCycle = 6,  ///< stream, on-board -> sim: a vision cycle's estimate and features
  kBye = 7,          ///< stream, sim -> on-board: the run is over
};

/// Lockstep: each side waits for the other (the same results as in one process). Real time:
/// neither waits; late data is dropped or used late.
enum class LinkMode : std::uint8_t { kLockstep = 0, kRealtime = 1 };

/// What the controller is to hold (control::Reference on the wire).
struct WireReference {
  double north_m{0}, east_m{0}, height_m{0}, psi{0};
  double offset_north_m{0}, offset_east_m{0};
  bool follow_target{false}, fly{true};
};

/// The samples since the last frame, the reference, and what the on-board computer is to do.
struct SensorFrame {
  TimeUs t_us{0};        ///< the simulation's tick
  bool control{false};   ///< a controller cycle is due: answer with a command
  std::optional<std::uint32_t> field_seq;  ///< a vision cycle is due on this field (stream) ...
  TimeUs field_t_us{0};                    ///< ... whose image time (mid-exposure) is this
  WireReference reference;
  std::vector<ImuSample> imu;
  std::vector<AhrsSample> ahrs;
  std::vector<AltimeterSample> altimeter;
  std::vector<ServoSample> servo;
};

/// The controller's mode and command models (for telemetry and the metrics).
struct ControlStatus {
  std::uint8_t mode{1};    ///< control::ControlMode
  std::uint8_t phase{255}; ///< control::FlightPhase; 255: not yet set
  bool position_model_running{false};
  double model_north_m{0}, model_east_m{0};
  std::array<double, 4> inner_model{};  ///< roll, pitch, yaw, heave models (control::Axis order)
  std::uint32_t servo_faults{0};        ///< SensorFault bits the controller's servo monitor found
};

/// The on-board side's link counters, reported with every command.
struct OnboardCounters {
  std::uint32_t frames{0};            ///< sensor frames taken
  std::uint32_t frames_lost{0};       ///< missing from the sequence
  std::uint32_t frames_stale{0};      ///< arrived after a later one (reordered) or twice: not taken
  std::uint32_t rejected{0};          ///< malformed, corrupt, foreign or unexpected packets
  std::uint32_t fields{0};            ///< fields taken
  std::uint32_t fields_missed{0};     ///< vision cycles whose field did not arrive in time
  std::uint32_t estimate_timeouts{0}; ///< controller cycles on the aiding sensors alone (no fresh estimate)
  std::uint32_t vision_cycles{0};     ///< vision cycles done
};

/// The answer to a sensor frame: the command if one was asked for, the estimate the
/// controller holds, its status and the on-board counters.
struct CommandMsg {
  std::uint32_t ack_seq{0};  ///< the frame answered
  TimeUs t_us{0};            ///< that frame's tick
  std::optional<Command> command;
  NavEstimate nav;
  ControlStatus status;
  OnboardCounters counters;
};

/// One camera field for a vision cycle.
struct FieldMsg {
  std::uint32_t field_seq{0};
  TimeUs cycle_us{0};  ///< the tick of the vision cycle that takes it
  Image image;         ///< stride = width on the wire
};

/// One feature of a vision cycle (vision::FeatureReport on the wire).
struct WireFeature {
  std::int32_t id{0};
  std::uint8_t status{0};  ///< vision::FeatureStatus
  double predicted_u_px{0}, predicted_v_px{0}, measured_u_px{0}, measured_v_px{0};
  double peak{0}, second_peak{0}, nis{0}, mean_nis{0};
};

/// A vision cycle's outcome (telemetry: the estimate judged against the truth, the features).
struct VisionCycleMsg {
  std::uint32_t field_seq{0};
  TimeUs cycle_us{0};
  NavEstimate nav;
  std::vector<WireFeature> features;
};

/// The first message: how the on-board computer is to run.
struct Hello {
  LinkMode mode{LinkMode::kLockstep};
  std::uint16_t udp_port{0};  ///< where the simulation takes datagrams (its stream peer's address)
  std::string config_yaml;    ///< the on-board configuration (onboard/onboard_config.h)
  std::vector<double> design_point;  ///< control::DesignPoint, 38 numbers (onboard/wire_convert.h)
};

struct HelloAck {
  std::uint16_t udp_port{0};  ///< where the on-board computer takes datagrams
  std::string software;       ///< its name and version, for the run's records
};

struct Bye {};

using Message = std::variant<Hello, HelloAck, SensorFrame, FieldMsg, CommandMsg, VisionCycleMsg, Bye>;

/// Why a message was refused.
enum class DecodeError { kShort, kMagic, kVersion, kType, kLength, kChecksum, kPayload };
const char* DecodeErrorName(DecodeError e);

struct Packet {
  std::uint32_t seq{0};
  Message message;
};

/// A whole message: header and payload.
std::vector<std::uint8_t> Encode(std::uint32_t seq, const Message& message);
/// The same for a field, without copying it into a Message first.
std::vector<std::uint8_t> Encode(std::uint32_t seq, const FieldMsg& field);

/// A whole message (a datagram, or a stream message once all of it is in).
struct DecodeResult {
  std::optional<Packet> packet;
  DecodeError error{DecodeError::kShort};
};
DecodeResult Decode(std::span<const std::uint8_t> bytes, std::size_t max_payload_bytes);

/// The payload size a header announces, once the header's magic and version are checked (for
/// reading a stream message by message); the error otherwise.
struct HeaderCheck {
  std::optional<std::size_t> payload_bytes;
  DecodeError error{DecodeError::kShort};
};
HeaderCheck CheckHeader(std::span<const std::uint8_t> header, std::size_t max_payload_bytes);

}  // namespace heli::link
