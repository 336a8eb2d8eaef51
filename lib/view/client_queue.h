// The server's bound on each page it feeds. Updates are queued per client by
// the side that folds the swarm (which must never wait for a page), and
// written out by that client's connection. A client that stops reading
// (a stalled tab, a socket never read) fills its queue: it is then cut off
// rather than holding memory or the swarm's side. The number of clients is
// bounded too.
#ifndef SWARMPROOF_VIEW_CLIENT_QUEUE_H_
#define SWARMPROOF_VIEW_CLIENT_QUEUE_H_

#include <cstddef>
#include <deque>
#include <optional>
#include <string>

namespace swarmproof::view {

struct ClientLimits {
  size_t max_clients = 8;            // event streams at once; more are refused (503)
  size_t max_queued_bytes = 1 << 20;  // per client: past this it is cut off
  size_t max_queued_messages = 64;   // per client, likewise
};

class ClientQueue {
 public:
  explicit ClientQueue(ClientLimits limits) : limits_(limits) {}

  // Queues `message` unless that would pass a bound, in which case the queue
  // is emptied and marked overflowed for good (the client is to be cut off);
  // returns false then, and for every push after.
  bool Push(std::string message);
  // The oldest message, if any.
  std::optional<std::string> Pop();

  bool overflowed() const { return overflowed_; }
  size_t bytes() const { return bytes_; }
  size_t size() const { return messages_.size(); }
  // The most bytes held at once (for tests and the server's stats).
  size_t peak_bytes() const { return peak_bytes_; }

 private:
  ClientLimits limits_;
  std::deque<std::string> messages_;
  size_t bytes_ = 0;
  size_t peak_bytes_ = 0;
  bool overflowed_ = false;
};

// Whether one more client may be admitted when `current` are connected.
inline bool CanAdmit(const ClientLimits& limits, size_t current) { return current < limits.max_clients; }

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_CLIENT_QUEUE_H_
