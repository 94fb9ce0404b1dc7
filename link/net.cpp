#include "link/net.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace heli::link {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw LinkError(what + ": " + std::strerror(errno)); }

void SetNonBlocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) Fail("fcntl");
}

Fd MakeSocket(int type) {
  Fd fd(socket(AF_INET, type | SOCK_CLOEXEC, 0));
  if (!fd.valid()) Fail("socket");
  SetNonBlocking(fd.get());
  return fd;
}

Endpoint Name(int fd, bool peer) {
  Endpoint e;
  socklen_t len = sizeof(e.addr);
  const int r = peer ? getpeername(fd, reinterpret_cast<sockaddr*>(&e.addr), &len)
                     : getsockname(fd, reinterpret_cast<sockaddr*>(&e.addr), &len);
  if (r < 0) Fail(peer ? "getpeername" : "getsockname");
  return e;
}

bool WaitFor(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  const int r = poll(&p, 1, timeout_ms);
  if (r < 0 && errno != EINTR) Fail("poll");
  return r > 0;
}

}  // namespace

std::string Endpoint::ToString() const {
  char host[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &addr.sin_addr, host, sizeof(host));
  return std::string(host) + ":" + std::to_string(ntohs(addr.sin_port));
}

bool Endpoint::operator==(const Endpoint& o) const {
  return addr.sin_addr.s_addr == o.addr.sin_addr.s_addr && addr.sin_port == o.addr.sin_port;
}

Endpoint MakeEndpoint(const std::string& host, std::uint16_t port) {
  Endpoint e;
  e.addr.sin_family = AF_INET;
  e.addr.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &e.addr.sin_addr) == 1) return e;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || !found) {
    throw LinkError("'" + host + "': not an IPv4 address or a host name that resolves");
  }
  e.addr.sin_addr = reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr;
  freeaddrinfo(found);
  return e;
}

Endpoint ParseEndpoint(const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos || colon == 0) throw LinkError("'" + host_port + "': expected HOST:PORT");
  const std::string port_text = host_port.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65535) {
    throw LinkError("'" + host_port + "': the port must be 0..65535");
  }
  return MakeEndpoint(host_port.substr(0, colon), static_cast<std::uint16_t>(port));
}

Fd::~Fd() {
  if (fd_ >= 0) close(fd_);
}

Fd& Fd::operator=(Fd&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

UdpSocket::UdpSocket(const Endpoint& local) : fd_(MakeSocket(SOCK_DGRAM)), buffer_(kMaxDatagramBytes + 1) {
  // Room for a burst: a lockstep run's frames and a real-time run's late ones.
  const int bytes = 1 << 20;
  setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes));
  if (bind(fd_.get(), reinterpret_cast<const sockaddr*>(&local.addr), sizeof(local.addr)) < 0) {
    Fail("bind udp " + local.ToString());
  }
}

Endpoint UdpSocket::local() const { return Name(fd_.get(), false); }

void UdpSocket::SendTo(const Endpoint& to, std::span<const std::uint8_t> bytes) {
  const ssize_t n = sendto(fd_.get(), bytes.data(), bytes.size(), MSG_NOSIGNAL,
                           reinterpret_cast<const sockaddr*>(&to.addr), sizeof(to.addr));
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != ECONNREFUSED && errno != ENOBUFS) {
    Fail("sendto " + to.ToString());
  }
}

std::optional<std::vector<std::uint8_t>> UdpSocket::Receive(int timeout_ms, Endpoint& from) {
  if (timeout_ms > 0 && !WaitFor(fd_.get(), POLLIN, timeout_ms)) return std::nullopt;
  socklen_t len = sizeof(from.addr);
  // One byte more than the largest datagram: a longer one shows as too long (and is refused).
  const ssize_t n = recvfrom(fd_.get(), buffer_.data(), buffer_.size(), MSG_TRUNC,
                             reinterpret_cast<sockaddr*>(&from.addr), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED || errno == EINTR) return std::nullopt;
    Fail("recvfrom");
  }
  const auto size = std::min(static_cast<std::size_t>(n), buffer_.size());
  return std::vector<std::uint8_t>(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(size));
}

TcpStream::TcpStream(Fd fd) : fd_(std::move(fd)) {
  const int one = 1;  // small messages (vision cycles) go at once
  setsockopt(fd_.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
}

TcpStream TcpStream::Connect(const Endpoint& to, int timeout_ms) {
  Fd fd = MakeSocket(SOCK_STREAM);
  if (connect(fd.get(), reinterpret_cast<const sockaddr*>(&to.addr), sizeof(to.addr)) < 0 && errno != EINPROGRESS) {
    Fail("connect " + to.ToString());
  }
  if (!WaitFor(fd.get(), POLLOUT, timeout_ms)) throw LinkError("connect " + to.ToString() + ": timed out");
  int error = 0;
  socklen_t len = sizeof(error);
  getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &error, &len);
  if (error != 0) {
    errno = error;
    Fail("connect " + to.ToString());
  }
  return TcpStream(std::move(fd));
}

void TcpStream::Send(std::span<const std::uint8_t> bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = send(fd_.get(), bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      if (!WaitFor(fd_.get(), POLLOUT, 10'000)) throw LinkError("stream: the peer takes nothing for 10 s");
    } else {
      Fail("stream send");
    }
  }
}

bool TcpStream::Read(int timeout_ms, std::vector<std::uint8_t>& out) {
  if (timeout_ms > 0 && !WaitFor(fd_.get(), POLLIN, timeout_ms)) return true;
  std::uint8_t chunk[65536];
  while (true) {
    const ssize_t n = recv(fd_.get(), chunk, sizeof(chunk), 0);
    if (n > 0) {
      out.insert(out.end(), chunk, chunk + n);
      if (static_cast<std::size_t>(n) < sizeof(chunk)) return true;
    } else if (n == 0) {
      return false;
    } else if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      return true;
    } else if (errno == ECONNRESET) {
      return false;
    } else {
      Fail("stream recv");
    }
  }
}

Endpoint TcpStream::peer() const { return Name(fd_.get(), true); }
Endpoint TcpStream::local() const { return Name(fd_.get(), false); }

TcpListener::TcpListener(const Endpoint& local) : fd_(MakeSocket(SOCK_STREAM)) {
  const int one = 1;
  setsockopt(fd_.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (bind(fd_.get(), reinterpret_cast<const sockaddr*>(&local.addr), sizeof(local.addr)) < 0) {
    Fail("bind " + local.ToString());
  }
  if (listen(fd_.get(), 1) < 0) Fail("listen " + local.ToString());
}

Endpoint TcpListener::local() const { return Name(fd_.get(), false); }

std::optional<TcpStream> TcpListener::Accept(int timeout_ms) {
  if (!WaitFor(fd_.get(), POLLIN, timeout_ms)) return std::nullopt;
  Fd fd(accept4(fd_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
  if (!fd.valid()) return std::nullopt;
  return TcpStream(std::move(fd));
}

void StreamReader::Feed(std::span<const std::uint8_t> bytes) {
  if (broken_) return;
  if (start_ > 0 && start_ == buffer_.size()) buffer_.clear(), start_ = 0;
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<std::vector<std::uint8_t>> StreamReader::Next() {
  if (broken_) return std::nullopt;
  const std::span<const std::uint8_t> pending(buffer_.data() + start_, buffer_.size() - start_);
  if (pending.size() < kHeaderBytes) return std::nullopt;
  const HeaderCheck header = CheckHeader(pending, max_payload_);
  if (!header.payload_bytes) {
    broken_ = true;
    error_ = header.error;
    buffer_.clear();
    start_ = 0;
    return std::nullopt;
  }
  const std::size_t size = kHeaderBytes + *header.payload_bytes;
  if (pending.size() < size) {
    if (start_ > 0) buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_)), start_ = 0;
    return std::nullopt;
  }
  std::vector<std::uint8_t> message(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(size));
  start_ += size;
  return message;
}

bool WaitReadable(std::span<const int> fds, int timeout_ms) {
  std::vector<pollfd> p;
  for (int fd : fds) p.push_back({fd, POLLIN, 0});
  const int r = poll(p.data(), p.size(), timeout_ms);
  if (r < 0 && errno != EINTR) Fail("poll");
  return r > 0;
}

}  // namespace heli::link
