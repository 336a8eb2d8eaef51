// swarmctl view: a local web page of a live swarm (as an enrolled observer,
// over DDS) or of a finished run (its record), docs/view.md.
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "platform/credentials.h"
#include "platform/file_io.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/live_view.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/network_options.h"
#include "tools/swarmctl/trust_io.h"
#include "view/replay_clock.h"
#include "view/view_record.h"

namespace swarmproof::swarmctl {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct ViewOptions {
  std::string record;  // a run directory or its run.json: replay
  NetworkOptions net;
  CLI::Option* domain_option = nullptr;
  std::string credential_dir;
  std::string mission_path;
  std::optional<uint64_t> seed;
  size_t robots = 0;
  std::string listen = "127.0.0.1:8088";
  std::string calibration;
  size_t max_clients = 8;
  size_t max_queue_kib = 1024;
  double duration_s = 0;
  bool json = false;
};

volatile sig_atomic_t g_stop = 0;
void OnStop(int) { g_stop = 1; }

uint64_t WallMs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<milliseconds>(Clock::now().time_since_epoch()).count());
}

// Until a signal, or --duration-s.
bool KeepGoing(const ViewOptions& o, Clock::time_point start) {
  if (g_stop) return false;
  return o.duration_s <= 0 || Clock::now() - start < std::chrono::duration<double>(o.duration_s);
}

void Announce(const ViewOptions& o, const std::string& url, const std::string& mode, const std::string& what) {
  if (o.json) {
    std::cout << json{{"url", url}, {"mode", mode}, {"source", what}}.dump() << std::endl;
  } else {
    std::cout << "view: " << url << " (" << mode << ", " << what << "; Ctrl-C stops)" << std::endl;
  }
}

Result<ViewServerOptions> ServerOptions(const ViewOptions& o, const std::string& mode) {
  auto listen = ParseListen(o.listen);
  if (!listen.ok()) return listen.failure();
  ViewServerOptions s;
  s.address = listen->first;
  s.port = listen->second;
  s.mode = mode;
  s.limits.max_clients = o.max_clients;
  s.limits.max_queued_bytes = o.max_queue_kib * 1024;
  s.calibration_path = o.calibration;
  return s;
}

std::optional<Mission> LoadMissionOrSay(const std::string& path, int* rc) {
  auto m = LoadMission(path);
  if (!m.ok()) {
    PrintError(m.error());
    *rc = kExitUsage;
    return std::nullopt;
  }
  return std::move(m).value();
}

int RunLive(const ViewOptions& o) {
  if (o.domain_option->count() == 0 && std::getenv("SWARMPROOF_DOMAIN") == nullptr) {
    PrintError("view: a live view needs --domain (or a run's directory to replay)");
    return kExitUsage;
  }
  if (o.credential_dir.empty()) {
    PrintError("view: a live view needs --credential DIR, an observer's (swarmctl enroll --role observer)");
    return kExitUsage;
  }
  auto me = LoadIdentity(o.credential_dir, UnixNowMs(), Role::kObserver);
  if (!me.ok()) {
    PrintError(me.error());
    return kExitUsage;
  }
  int rc = 0;
  std::optional<Mission> mission;
  if (!o.mission_path.empty() && !(mission = LoadMissionOrSay(o.mission_path, &rc))) return rc;
  std::vector<view::TaskCell> tasks;
  if (mission && o.seed && o.robots > 0) tasks = SimulatorTasks(*mission, o.robots, *o.seed);
  const bool maze = mission && mission->kind == MissionKind::kMaze;
  auto options = ServerOptions(o, "live");
  if (!options.ok()) {
    PrintError(options.error());
    return kExitUsage;
  }
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  auto trust = SwarmTrust::Open(domain->participant(), me->operator_key, o.net.domain, me->identity);
  if (!trust.ok()) {
    PrintError(trust.error());
    return kExitNegative;
  }
  // Only the signed broadcasts: an observer subscribes to nothing boxed.
  auto status_topic = dds::Topic<swarmproof_wire_RobotStatus>::Create(domain->participant());
  auto world_topic = dds::Topic<swarmproof_wire_WorldStatus>::Create(domain->participant());
  if (!status_topic.ok() || !world_topic.ok()) {
    PrintError("view: cannot create the DDS topics");
    return kExitUsage;
  }
  auto status_reader = dds::ContractReader(*status_topic);
  auto world_reader = dds::ContractReader(*world_topic);
  if (!status_reader.ok() || !world_reader.ok()) {
    PrintError("view: cannot create the DDS readers");
    return kExitUsage;
  }
  auto live = LiveView::Start(view::MakeArena(mission ? &*mission : nullptr, maze, tasks), *options);
  if (!live.ok()) {
    PrintError(live.error());
    return kExitUsage;
  }
  Announce(o, (*live)->server().url(), "live", "DDS domain " + std::to_string(o.net.domain));
  const auto start = Clock::now();
  while (KeepGoing(o, start)) {
    trust->Poll();
    // What did not open (forged, replayed, another operator's) is dropped.
    if (auto b = dds::TakeOpened(*status_reader, 256, trust->keyring(), trust->Me()); b.ok()) {
      trust->Count(*b);
      for (const auto& r : b->messages) (*live)->Add(r.message);
    }
    if (auto b = dds::TakeOpened(*world_reader, 64, trust->keyring(), trust->Me()); b.ok()) {
      trust->Count(*b);
      for (const auto& w : b->messages) (*live)->Add(w.message);
    }
    (*live)->Tick();
    std::this_thread::sleep_for(milliseconds(20));
  }
  (*live)->server().Stop();
  return kExitOk;
}

// The record's "view": from DIR/run.json, or the file itself.
Result<view::Timeline> LoadTimeline(const std::string& where) {
  struct stat st {};
  const bool dir = ::stat(where.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
  const std::string path = dir ? where + "/run.json" : where;
  auto text = ReadFileText(path);
  if (!text.ok()) return text.failure().Wrapped(path + ": ");
  const json record = json::parse(*text, nullptr, false);
  if (record.is_discarded() || !record.is_object()) return Error::Corruption(path + ": not a run record (JSON)");
  auto t = view::ReadTimeline(record.contains("view") ? record["view"] : json());
  if (!t.ok()) return t.failure().Wrapped(path + ": ");
  return t;
}

int RunReplay(const ViewOptions& o) {
  auto timeline = LoadTimeline(o.record);
  if (!timeline.ok()) {
    PrintError(timeline.error());
    return kExitUsage;
  }
  view::ArenaInfo arena = timeline->arena;
  if (!o.mission_path.empty()) {
    int rc = 0;
    auto mission = LoadMissionOrSay(o.mission_path, &rc);
    if (!mission) return rc;
    view::LabelArena(*mission, &arena);
  }
  auto options = ServerOptions(o, "replay");
  if (!options.ok()) {
    PrintError(options.error());
    return kExitUsage;
  }
  // The page's controls arrive on a server thread; this loop takes them.
  std::mutex controls_mu;
  std::vector<json> controls;
  options->on_control = [&](const json& c) {
    std::lock_guard lock(controls_mu);
    if (controls.size() < 256) controls.push_back(c);
  };
  auto server = ViewServer::Start(*options);
  if (!server.ok()) {
    PrintError(server.error());
    return kExitUsage;
  }
  Announce(o, (*server)->url(), "replay", o.record);
  view::ReplayClock clock(timeline->end_ms());
  clock.Play(WallMs());
  auto model = std::make_unique<view::ViewModel>(arena);
  size_t next = 0;
  uint64_t cursor = 0, folded_to = 0;
  auto replay_json = [&](uint64_t at) {
    return json{{"position_ms", at}, {"end_ms", clock.end_ms()}, {"playing", clock.playing(WallMs())},
                {"speed", clock.speed()}};
  };
  const auto start = Clock::now();
  while (KeepGoing(o, start)) {
    std::vector<json> taken;
    {
      std::lock_guard lock(controls_mu);
      taken.swap(controls);
    }
    const uint64_t wall = WallMs();
    for (const json& c : taken) {
      const std::string action = c["action"].get<std::string>();
      const double value = c.contains("value") && c["value"].is_number() ? c["value"].get<double>() : 0;
      if (action == "play") clock.Play(wall);
      else if (action == "pause") clock.Pause(wall);
      else if (action == "speed") clock.SetSpeed(value, wall);
      else if (action == "seek") clock.Seek(value > 0 ? static_cast<uint64_t>(value) : 0, wall);
    }
    const uint64_t at = clock.Position(wall);
    if (at < folded_to) {  // back in time: fold again from the start
      model = std::make_unique<view::ViewModel>(arena);
      next = 0;
      cursor = 0;
      (*server)->ResetClients();
    }
    next = view::FoldTimeline(*timeline, at, model.get(), next);
    folded_to = at;
    json frame = model->Frame(&cursor);
    frame["replay"] = replay_json(at);
    (*server)->Publish(frame.dump(), [&] {
      json s = model->Snapshot();
      s["replay"] = replay_json(at);
      return s.dump();
    });
    std::this_thread::sleep_for(LiveView::kFrame);
  }
  (*server)->Stop();
  return kExitOk;
}

int RunView(const ViewOptions& o) {
  signal(SIGINT, OnStop);
  signal(SIGTERM, OnStop);
  signal(SIGPIPE, SIG_IGN);  // a page that goes away is a failed write, not the end
  return o.record.empty() ? RunLive(o) : RunReplay(o);
}

}  // namespace

void RegisterViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand(
      "view",
      "Serve a web page of the swarm: live over DDS as an enrolled observer (--domain, --credential), or a finished "
      "run's replay (swarmctl view runs/DIR/). Prints the page's URL; Ctrl-C stops (exit 0). Secret inputs (colours, "
      "cells, actions) are shown only with --mission, the plaintext the operator holds. Projector mode: add "
      "?projector=1 to the URL (c: calibrate the four corners, s: save to --calibration).");
  view->add_option("record", o->record, "A run's directory (or its run.json) to replay; none: the live swarm");
  o->domain_option = o->net.Add(view, /*required=*/false);
  view->add_option("--credential", o->credential_dir,
                   "Live: an observer's credential directory (swarmctl enroll --role observer)");
  view->add_option("--mission", o->mission_path, "The plaintext mission: label tasks and operations, draw the maze");
  view->add_option("--seed", o->seed, "Live, with --mission and --robots: the simulator's seed, to draw its tasks")
      ->check(UnsignedRange(0, UINT64_MAX));
  view->add_option("--robots", o->robots, "Live, with --seed: the simulator's robot count")
      ->check(UnsignedRange(1, 1000));
  view->add_option("--listen", o->listen, "ADDR:PORT to serve on (port 0: any free one)")->capture_default_str();
  view->add_option("--calibration", o->calibration,
                   "The projector's four-corner calibration file: read if it exists, written by the page's save");
  view->add_option("--max-clients", o->max_clients, "Pages served at once; more are refused (503)")
      ->capture_default_str()
      ->check(UnsignedRange(1, 64));
  view->add_option("--max-queue-kib", o->max_queue_kib,
                   "Updates held per page that is not reading, KiB; past it the page is cut off")
      ->capture_default_str()
      ->check(UnsignedRange(16, 65536));
  view->add_option("--duration-s", o->duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 7 * 86400.0));
  view->add_flag("--json", o->json, "Print the URL as one JSON line");
  OnRun(view, [o] { return RunView(*o); });
}

}  // namespace swarmproof::swarmctl
