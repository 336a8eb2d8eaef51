#include "tools/swarmctl/view_server.h"

#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <list>
#include <mutex>
#include <thread>
#include <utility>

#include <httplib.h>

#include "platform/file_io.h"
#include "platform/output_file.h"
#include "tools/swarmctl/view_assets.h"
#include "view/origin.h"

namespace swarmproof::swarmctl {

using nlohmann::json;

json ToJson(const ViewServerStats& s) {
  return {{"clients", s.clients},
          {"clients_served", s.clients_served},
          {"clients_refused", s.clients_refused},
          {"clients_dropped", s.clients_dropped},
          {"requests_refused", s.requests_refused},
          {"frames", s.frames},
          {"peak_queue_bytes", s.peak_queue_bytes}};
}

Result<std::pair<std::string, uint16_t>> ParseListen(const std::string& text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return Error::InvalidArgument("--listen: \"" + text + "\" is not ADDR:PORT");
  }
  std::string host = text.substr(0, colon);
  if (host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port_text = text.substr(colon + 1);
  if (port_text.size() > 5 || !std::all_of(port_text.begin(), port_text.end(), ::isdigit)) {
    return Error::InvalidArgument("--listen: port \"" + port_text + "\" is not a number in 0..65535");
  }
  const unsigned long port = std::stoul(port_text);
  if (port > 65535) return Error::InvalidArgument("--listen: port " + port_text + " is not in 0..65535");
  if (host.empty()) return Error::InvalidArgument("--listen: no address in \"" + text + "\"");
  return std::pair<std::string, uint16_t>{host, static_cast<uint16_t>(port)};
}

namespace {

constexpr auto kKeepAlive = std::chrono::seconds(1);  // a comment line when nothing happens
constexpr time_t kWriteTimeoutS = 2;                   // a client that takes no bytes this long is cut off
constexpr size_t kMaxRequestBody = 64 * 1024;
// The kernel's send buffer per connection, fixed (no autotuning to
// megabytes): a client that stops reading then stalls the writes within a
// few updates, and memory held for it stays bounded outside our queue too.
constexpr int kSendBuffer = 64 * 1024;

struct Client {
  explicit Client(view::ClientLimits limits) : queue(limits) {}
  view::ClientQueue queue;
  bool has_snapshot = false;
  bool counted_drop = false;
};

}  // namespace

struct ViewServer::Impl {
  ViewServerOptions options;
  view::OriginPolicy policy;
  httplib::Server http;
  std::thread thread;
  uint16_t port = 0;
  std::atomic<bool> stopping{false};

  mutable std::mutex mu;
  std::condition_variable changed;
  std::list<std::shared_ptr<Client>> clients;
  ViewServerStats stats;
  std::string last_frame = "{}";
  view::Corners corners = view::DefaultCorners();

  json CalibrationReply() const {
    json j = view::CalibrationJson(corners);
    auto h = view::ArenaToPage(corners);
    json m = json::array();
    if (h.ok()) {
      for (int r = 0; r < 3; ++r) m.push_back({(*h)(r, 0), (*h)(r, 1), (*h)(r, 2)});
    }
    j["matrix"] = m;
    j["saved_to"] = options.calibration_path.empty() ? json(nullptr) : json(options.calibration_path);
    return j;
  }

  void Routes();
  void Events(const httplib::Request&, httplib::Response& res);
};

void ViewServer::Impl::Events(const httplib::Request&, httplib::Response& res) {
  auto client = std::make_shared<Client>(options.limits);
  {
    std::lock_guard lock(mu);
    if (!view::CanAdmit(options.limits, clients.size())) {
      ++stats.clients_refused;
      res.status = 503;
      res.set_content("too many viewers: at most " + std::to_string(options.limits.max_clients) + "\n", "text/plain");
      return;
    }
    clients.push_back(client);
    ++stats.clients_served;
    stats.clients = clients.size();
  }
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, client](size_t, httplib::DataSink& sink) {
        std::string message;
        {
          std::unique_lock lock(mu);
          changed.wait_for(lock, kKeepAlive, [&] { return stopping || client->queue.overflowed() || client->queue.size() > 0; });
          if (stopping || client->queue.overflowed()) return false;  // cut off: the connection closes
          if (auto m = client->queue.Pop()) message = "data: " + *m + "\n\n";
        }
        if (message.empty()) message = ": keep-alive\n\n";
        // Blocks this connection's thread only, and at most kWriteTimeoutS.
        const auto before = std::chrono::steady_clock::now();
        if (sink.write(message.data(), message.size())) return true;
        // Gone (closed at once) or stalled (the write timed out): either way
        // the stream ends here; a stalled one is counted as cut off.
        if (std::chrono::steady_clock::now() - before >= std::chrono::seconds(kWriteTimeoutS)) {
          std::lock_guard lock(mu);
          if (!client->counted_drop) {
            client->counted_drop = true;
            ++stats.clients_dropped;
          }
        }
        return false;
      },
      [this, client](bool) {
        std::lock_guard lock(mu);
        clients.remove(client);
        stats.clients = clients.size();
      });
}

void ViewServer::Impl::Routes() {
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    std::optional<std::string> origin;
    if (req.has_header("Origin")) origin = req.get_header_value("Origin");
    const auto verdict = view::CheckRequest(policy, req.get_header_value("Host"), origin);
    if (verdict == view::OriginVerdict::kAllowed) return httplib::Server::HandlerResponse::Unhandled;
    {
      std::lock_guard lock(mu);
      ++stats.requests_refused;
    }
    res.status = 403;
    res.set_content(verdict == view::OriginVerdict::kBadHost ? "refused: not this server's host name\n"
                                                             : "refused: a request from another origin\n",
                    "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  for (const ViewAsset& a : ViewAssets()) {
    auto serve = [a](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_header("Content-Security-Policy",
                     "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; "
                     "connect-src 'self'; frame-ancestors 'none'");
      res.set_header("X-Content-Type-Options", "nosniff");
      res.set_content(std::string(a.bytes), std::string(a.content_type).c_str());
    };
    http.Get(std::string(a.path), serve);
    if (a.path == "/index.html") http.Get("/", serve);
  }
  http.Get("/events", [this](const httplib::Request& req, httplib::Response& res) { Events(req, res); });
  http.Get("/state", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mu);
    res.set_content(last_frame, "application/json");
  });
  http.Get("/stats", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mu);
    json j = ToJson(stats);
    j["mode"] = options.mode;
    j["max_clients"] = options.limits.max_clients;
    j["max_queued_bytes"] = options.limits.max_queued_bytes;
    j["max_queued_messages"] = options.limits.max_queued_messages;
    res.set_content(j.dump(), "application/json");
  });
  http.Get("/mode", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(json{{"mode", options.mode}}.dump(), "application/json");
  });
  http.Get("/calibration", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mu);
    res.set_content(CalibrationReply().dump(), "application/json");
  });
  http.Post("/calibration", [this](const httplib::Request& req, httplib::Response& res) {
    const json body = json::parse(req.body, nullptr, false);
    auto asked = view::ParseCalibration(body);
    if (!asked.ok()) {
      res.status = 400;
      res.set_content(json{{"error", asked.error()}}.dump(), "application/json");
      return;
    }
    std::lock_guard lock(mu);
    if (!options.calibration_path.empty()) {
      // The file is a calibration (checked when the server started) or new:
      // replacing it replaces only what this command writes.
      auto out = CheckOutputFile(options.calibration_path, /*force=*/true);
      Status s = out.ok() ? WriteOutputFile(*out, view::CalibrationJson(*asked).dump(2) + "\n") : out.failure();
      if (!s.ok()) {
        res.status = 500;
        res.set_content(json{{"error", s.error()}}.dump(), "application/json");
        return;
      }
    }
    corners = *asked;
    res.set_content(CalibrationReply().dump(), "application/json");
  });
  http.Post("/control", [this](const httplib::Request& req, httplib::Response& res) {
    if (options.mode != "replay" || !options.on_control) {
      res.status = 409;
      res.set_content(json{{"error", "a live view has no replay controls"}}.dump(), "application/json");
      return;
    }
    const json body = json::parse(req.body, nullptr, false);
    if (!body.is_object() || !body.contains("action") || !body["action"].is_string()) {
      res.status = 400;
      res.set_content(json{{"error", "need {\"action\": ..., \"value\": ...}"}}.dump(), "application/json");
      return;
    }
    options.on_control(body);
    res.set_content("{}", "application/json");
  });
}

Result<std::unique_ptr<ViewServer>> ViewServer::Start(ViewServerOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->options = std::move(options);
  if (const std::string& path = impl->options.calibration_path; !path.empty()) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0) {
      auto text = ReadFileText(path);
      if (!text.ok()) return text.failure();
      auto corners = view::ParseCalibration(json::parse(*text, nullptr, false));
      if (!corners.ok()) {
        return Error::InvalidArgument(path + ": " + corners.error() + "; not a calibration file, so it is left alone");
      }
      impl->corners = *corners;
    }
  }
  Impl* p = impl.get();
  const size_t threads = impl->options.limits.max_clients + 8;  // streams, and room for the page's requests
  p->http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  p->http.set_write_timeout(kWriteTimeoutS, 0);
  p->http.set_read_timeout(5, 0);
  p->http.set_keep_alive_timeout(2);
  p->http.set_payload_max_length(kMaxRequestBody);
  p->http.set_socket_options([](socket_t sock) {
    httplib::default_socket_options(sock);
    const int size = kSendBuffer;
    ::setsockopt(sock, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);  // inherited by accepted sockets
  });
  p->Routes();
  const std::string& address = p->options.address;
  if (p->options.port == 0) {
    const int port = p->http.bind_to_any_port(address);
    if (port <= 0) return Error::InvalidArgument("--listen: cannot bind " + address + " (any port)");
    p->port = static_cast<uint16_t>(port);
  } else {
    if (!p->http.bind_to_port(address, p->options.port)) {
      return Error::InvalidArgument("--listen: cannot bind " + address + ":" + std::to_string(p->options.port) +
                                    " (in use, or not an address of this machine)");
    }
    p->port = p->options.port;
  }
  p->policy = view::PolicyFor(address, p->port);
  p->thread = std::thread([p] { p->http.listen_after_bind(); });
  return std::unique_ptr<ViewServer>(new ViewServer(std::move(impl)));
}

ViewServer::ViewServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

ViewServer::~ViewServer() { Stop(); }

std::string ViewServer::url() const {
  const std::string& a = impl_->options.address;
  const bool v6 = a.find(':') != std::string::npos;
  const std::string host = a == "0.0.0.0" ? "127.0.0.1" : a == "::" ? "[::1]" : v6 ? "[" + a + "]" : a;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

uint16_t ViewServer::port() const { return impl_->port; }

void ViewServer::Publish(const std::string& frame, const std::function<std::string()>& snapshot) {
  std::optional<std::string> snap;
  {
    std::lock_guard lock(impl_->mu);
    impl_->last_frame = frame;
    ++impl_->stats.frames;
    for (const auto& c : impl_->clients) {
      if (c->queue.overflowed()) continue;
      bool ok;
      if (!c->has_snapshot) {
        if (!snap) snap = snapshot();
        ok = c->queue.Push(*snap);
        c->has_snapshot = true;
      } else {
        ok = c->queue.Push(frame);
      }
      impl_->stats.peak_queue_bytes = std::max(impl_->stats.peak_queue_bytes, c->queue.peak_bytes());
      if (!ok && !c->counted_drop) {
        c->counted_drop = true;
        ++impl_->stats.clients_dropped;
      }
    }
  }
  impl_->changed.notify_all();
}

void ViewServer::ResetClients() {
  std::lock_guard lock(impl_->mu);
  for (const auto& c : impl_->clients) c->has_snapshot = false;
}

ViewServerStats ViewServer::stats() const {
  std::lock_guard lock(impl_->mu);
  return impl_->stats;
}

void ViewServer::Stop() {
  if (impl_->stopping.exchange(true)) return;
  impl_->changed.notify_all();
  impl_->http.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace swarmproof::swarmctl
