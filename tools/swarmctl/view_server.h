// The view's web server (cpp-httplib): the embedded page, a Server-Sent
// Events stream of the view's state, the projector's calibration and the
// replay's controls. The side that folds the swarm calls Publish; it only
// queues, per client, under a short lock, and never waits for a page: a
// client that stops reading fills its bounded queue and is cut off
// (lib/view/client_queue.h). Requests from another origin, or to a Host that
// is not the server's, are refused (lib/view/origin.h).
#ifndef SWARMPROOF_TOOLS_SWARMCTL_VIEW_SERVER_H_
#define SWARMPROOF_TOOLS_SWARMCTL_VIEW_SERVER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "util/result.h"
#include "view/client_queue.h"
#include "view/homography.h"

namespace swarmproof::swarmctl {

struct ViewServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 0;  // 0: any free port
  view::ClientLimits limits;
  std::string mode = "live";  // "live" or "replay": what the page shows
  // Where the projector's calibration is kept; empty: not saved, the default.
  std::string calibration_path;
  // Replay only: a control from the page ({"action": "play"|"pause"|"seek"|
  // "speed", "value": x}). Called on a server thread: it must only queue.
  std::function<void(const nlohmann::json&)> on_control;
};

struct ViewServerStats {
  size_t clients = 0;          // event streams open now
  uint64_t clients_served = 0;  // streams opened so far
  uint64_t clients_refused = 0;  // beyond max_clients
  uint64_t clients_dropped = 0;  // cut off: their queue overflowed, or a write to them timed out
  uint64_t requests_refused = 0;  // another origin or host
  uint64_t frames = 0;            // Publish calls
  size_t peak_queue_bytes = 0;    // the most any client's queue held
};
nlohmann::json ToJson(const ViewServerStats& s);

class ViewServer {
 public:
  // Binds and starts serving on its own threads. Fails, saying why, when the
  // address cannot be bound or the calibration file is unreadable.
  static Result<std::unique_ptr<ViewServer>> Start(ViewServerOptions options);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  std::string url() const;
  uint16_t port() const;

  // Sends `frame` to every client that has its snapshot; a client that has
  // none yet gets snapshot() first (called only then, under the lock).
  void Publish(const std::string& frame, const std::function<std::string()>& snapshot);
  // Every client gets a snapshot next (a replay went back in time).
  void ResetClients();
  ViewServerStats stats() const;
  // Stops serving and closes every stream. Idempotent.
  void Stop();

  struct Impl;

 private:
  explicit ViewServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "ADDR:PORT" (IPv4 or a name; "[v6]:PORT"), port 0..65535.
Result<std::pair<std::string, uint16_t>> ParseListen(const std::string& text);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_VIEW_SERVER_H_
