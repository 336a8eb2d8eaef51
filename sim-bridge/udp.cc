#include "sim-bridge/udp.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>

namespace swarmproof::bridge {
namespace {

std::string Errno(std::string_view what) { return std::string(what) + ": " + std::strerror(errno); }

struct AddrInfoDeleter {
  void operator()(addrinfo* a) const { freeaddrinfo(a); }
};

// The first datagram address `where` resolves to.
Result<std::unique_ptr<addrinfo, AddrInfoDeleter>> Resolve(const HostPort& where) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_protocol = IPPROTO_UDP;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(where.port);
  if (const int rc = getaddrinfo(where.host.c_str(), port.c_str(), &hints, &found); rc != 0) {
    return Error{where.ToString() + ": " + gai_strerror(rc)};
  }
  if (found == nullptr) return Error{where.ToString() + ": no address"};
  return std::unique_ptr<addrinfo, AddrInfoDeleter>(found);
}

// A non-blocking datagram socket of the family `a` needs.
Result<int> OpenNonBlocking(const addrinfo* a) {
  const int fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
  if (fd < 0) return Error{Errno("socket")};
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    const std::string why = Errno("fcntl(O_NONBLOCK)");
    close(fd);
    return Error{why};
  }
  return fd;
}

}  // namespace

std::string HostPort::ToString() const {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Result<HostPort> ParseHostPort(std::string_view text) {
  HostPort hp;
  std::string_view port;
  if (!text.empty() && text.front() == '[') {
    const size_t close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      return Error{"\"" + std::string(text) + "\" is not [IPV6]:PORT"};
    }
    hp.host = std::string(text.substr(1, close - 1));
    port = text.substr(close + 2);
  } else {
    const size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) return Error{"\"" + std::string(text) + "\" is not HOST:PORT"};
    hp.host = std::string(text.substr(0, colon));
    if (hp.host.find(':') != std::string::npos) {
      return Error{"\"" + std::string(text) + "\": write IPv6 addresses as [ADDRESS]:PORT"};
    }
    port = text.substr(colon + 1);
  }
  if (hp.host.empty()) return Error{"\"" + std::string(text) + "\" has no host"};
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535) {
    return Error{"\"" + std::string(text) + "\" has no valid port (0..65535)"};
  }
  hp.port = static_cast<uint16_t>(value);
  return hp;
}

Result<UdpSocket> UdpSocket::Bind(const HostPort& where) {
  auto ai = Resolve(where);
  if (!ai.ok()) return ai.failure();
  const addrinfo* a = ai->get();
  auto fd = OpenNonBlocking(a);
  if (!fd.ok()) return fd.failure();
  UdpSocket s(*fd);
  // Room for a burst: 64 robots at 10 Hz is about 64 kB/s; the bridge drains
  // once per tick, and a slow tick must not cost poses.
  const int rcvbuf = 1 << 20;
  (void)setsockopt(*fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  if (bind(*fd, a->ai_addr, a->ai_addrlen) != 0) return Error{Errno("bind " + where.ToString())};
  return s;
}

Result<UdpSocket> UdpSocket::SendingTo(const HostPort& to) {
  if (to.port == 0) return Error{to.ToString() + ": cannot send to port 0"};
  auto ai = Resolve(to);
  if (!ai.ok()) return ai.failure();
  const addrinfo* a = ai->get();
  auto fd = OpenNonBlocking(a);
  if (!fd.ok()) return fd.failure();
  UdpSocket s(*fd);
  std::memcpy(&s.to_, a->ai_addr, a->ai_addrlen);
  s.to_len_ = static_cast<socklen_t>(a->ai_addrlen);
  return s;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), to_(other.to_), to_len_(other.to_len_) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    to_ = other.to_;
    to_len_ = other.to_len_;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

Result<HostPort> UdpSocket::LocalAddress() const {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return Error{Errno("getsockname")};
  char host[INET6_ADDRSTRLEN] = {};
  HostPort hp;
  if (addr.ss_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(&addr);
    inet_ntop(AF_INET, &in->sin_addr, host, sizeof host);
    hp.port = ntohs(in->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&addr);
    inet_ntop(AF_INET6, &in6->sin6_addr, host, sizeof host);
    hp.port = ntohs(in6->sin6_port);
  } else {
    return Error{"getsockname: unexpected address family"};
  }
  hp.host = host;
  return hp;
}

Result<std::optional<std::string>> UdpSocket::Receive(size_t max_bytes, bool* truncated) {
  std::string buffer(max_bytes, '\0');
  // MSG_TRUNC: the return value is the datagram's real length, so an
  // oversize datagram is detected rather than silently cut.
  const ssize_t n = recv(fd_, buffer.data(), buffer.size(), MSG_TRUNC);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::optional<std::string>();
    return Error{Errno("recv")};
  }
  const size_t got = static_cast<size_t>(n);
  *truncated = got > max_bytes;
  buffer.resize(got > max_bytes ? max_bytes : got);
  return std::optional<std::string>(std::move(buffer));
}

Status UdpSocket::Send(std::string_view datagram) {
  const ssize_t n = sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to_), to_len_);
  if (n < 0) return Error{Errno("sendto")};
  return OkStatus();
}

}  // namespace swarmproof::bridge
