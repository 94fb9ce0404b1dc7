#pragma once
// Sockets for the link (POSIX, IPv4): datagrams for sensor frames and commands, one stream for
// fields and vision cycles, and the reader that cuts a stream into messages within a bounded
// buffer. Every socket is non-blocking; waits go through poll() with a timeout.
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <netinet/in.h>

#include "link/wire.h"

namespace heli::link {

/// A socket call failed, or the peer is gone.
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An IPv4 address and port.
struct Endpoint {
  sockaddr_in addr{};
  std::string ToString() const;
  bool operator==(const Endpoint& o) const;
};
/// "HOST:PORT" (a dotted quad or a name that resolves); LinkError naming it when it is not.
Endpoint ParseEndpoint(const std::string& host_port);
Endpoint MakeEndpoint(const std::string& host, std::uint16_t port);

/// Owns a file descriptor.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd();
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept;
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }

 private:
  int fd_{-1};
};

class UdpSocket {
 public:
  /// Bound to `local` (port 0: any free port).
  explicit UdpSocket(const Endpoint& local);
  Endpoint local() const;
  /// Sends one datagram (a full socket buffer drops it, as the network would).
  void SendTo(const Endpoint& to, std::span<const std::uint8_t> bytes);
  /// One datagram if one is waiting, within `timeout_ms` (0: don't wait); its sender in `from`.
  std::optional<std::vector<std::uint8_t>> Receive(int timeout_ms, Endpoint& from);
  int fd() const { return fd_.get(); }

 private:
  Fd fd_;
  std::vector<std::uint8_t> buffer_;
};

/// One connected stream.
class TcpStream {
 public:
  explicit TcpStream(Fd fd);
  /// Connects to `to`, within `timeout_ms`.
  static TcpStream Connect(const Endpoint& to, int timeout_ms);
  /// Sends the whole message (waits while the peer's buffer is full); LinkError when it is gone.
  void Send(std::span<const std::uint8_t> bytes);
  /// Reads what has arrived, within `timeout_ms`, into `out`; false once the peer has closed.
  bool Read(int timeout_ms, std::vector<std::uint8_t>& out);
  Endpoint peer() const;
  Endpoint local() const;
  int fd() const { return fd_.get(); }

 private:
  Fd fd_;
};

class TcpListener {
 public:
  explicit TcpListener(const Endpoint& local);
  Endpoint local() const;
  /// The first connection within `timeout_ms`, if any.
  std::optional<TcpStream> Accept(int timeout_ms);

 private:
  Fd fd_;
};

/// Cuts a byte stream into messages (decoded by the caller, with wire.h's checks). A header
/// that is not heli-hil's, of another version, or announces more than `max_payload_bytes`
/// breaks the stream (there is no telling where the next message would start): broken() is
/// then true, with the reason, and the connection is to be dropped. It holds one message's
/// bytes and what a read brought beyond it.
class StreamReader {
 public:
  explicit StreamReader(std::size_t max_payload_bytes) : max_payload_(max_payload_bytes) {}
  void Feed(std::span<const std::uint8_t> bytes);
  /// The next whole message's bytes (header and payload), once all of them are in.
  std::optional<std::vector<std::uint8_t>> Next();
  bool broken() const { return broken_; }
  DecodeError error() const { return error_; }

 private:
  std::size_t max_payload_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_{0};
  bool broken_{false};
  DecodeError error_{DecodeError::kShort};
};

/// Waits until one of `fds` is readable or `timeout_ms` passes; true if one is.
bool WaitReadable(std::span<const int> fds, int timeout_ms);

}  // namespace heli::link
