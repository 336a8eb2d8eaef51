// Minimal UDP sockets for tracker mode: one bound socket receiving pose
// datagrams, one sending command datagrams to a fixed address.
//
// Invariants: a socket binds only to the address it is given (the default is
// loopback; nothing here ever picks INADDR_ANY on its own); sockets are
// non-blocking and close on destruction. Addresses are numeric or resolvable
// host names, "HOST:PORT" or "[IPV6]:PORT".
//
// Thread-safety: none; one thread per socket.
#ifndef SWARMPROOF_SIM_BRIDGE_UDP_H_
#define SWARMPROOF_SIM_BRIDGE_UDP_H_

#include <sys/socket.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "util/result.h"

namespace swarmproof::bridge {

struct HostPort {
  std::string host;
  uint16_t port = 0;
  std::string ToString() const;
};

// "127.0.0.1:7900" -> {"127.0.0.1", 7900}; "[::1]:7900" -> {"::1", 7900}.
// Refuses an empty host, a missing or non-numeric port, a port above 65535.
// Port 0 is allowed (bind: any free port; send: refused by UdpSender).
Result<HostPort> ParseHostPort(std::string_view text);

class UdpSocket {
 public:
  // Binds a non-blocking datagram socket to exactly `where`.
  static Result<UdpSocket> Bind(const HostPort& where);
  // A non-blocking socket that sends to `to` (not bound, not connected: an
  // absent listener costs nothing and reports nothing).
  static Result<UdpSocket> SendingTo(const HostPort& to);

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  int fd() const { return fd_; }
  // The bound address (after Bind with port 0, the port the kernel chose).
  Result<HostPort> LocalAddress() const;

  // One datagram if one is waiting, nullopt if none, or the error. Datagrams
  // longer than max_bytes are truncated (and flagged by *truncated).
  Result<std::optional<std::string>> Receive(size_t max_bytes, bool* truncated);
  // Sends one datagram to the SendingTo address.
  Status Send(std::string_view datagram);

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
  sockaddr_storage to_{};
  socklen_t to_len_ = 0;
};

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_UDP_H_
