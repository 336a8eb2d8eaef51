// swarmctl status: the live swarm, one row per robot, from the statuses the
// robots the operator enrolled sign.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/keys.h"
#include "platform/dds/codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "mission/announcement.h"
#include "mission/mission_update.h"
#include "mission/tree_file.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/network_options.h"
#include "tools/swarmctl/trust_io.h"
#include "tools/swarmctl/tree_server.h"
#include "platform/credentials.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct StatusOptions {
  NetworkOptions net;
  std::string operator_key;
  std::string credential_dir;
  bool once = false;
  bool json = false;
  int listen_ms = 1500;
  bool wait_complete = false;
  int timeout_ms = 600000;
};

struct Heard {
  dds::StatusReport report;
  Clock::time_point at;
};

nlohmann::json RowJson(const Heard& h, Clock::time_point now) {
  const auto& r = h.report;
  return {{"robot", r.robot},
          {"root", r.root.empty() ? "" : r.root.hex()},
          {"mission_version", r.mission_version},
          {"index", r.index},
          {"size", r.size},
          {"x", r.position.x},
          {"y", r.position.y},
          {"proofs_sent", r.proofs_sent},
          {"proofs_received", r.proofs_received},
          {"proofs_rejected", r.proofs_rejected},
          {"paper_bytes_sent", r.paper_bytes_sent},
          {"bytes_sent", r.bytes_sent},
          {"operations_performed", r.operations_performed},
          {"messages_received", r.messages_received},
          {"samples_refused", r.samples_refused},
          {"refused_version", r.refused_version},
          {"refused_root", r.refused_root.empty() ? "" : r.refused_root.hex()},
          {"refused_reason", r.refused_reason},
          {"last_heard_ms", std::chrono::duration_cast<milliseconds>(now - h.at).count()}};
}

void PrintTable(const std::map<RobotId, Heard>& robots, Clock::time_point now) {
  std::printf("%6s %-14s %9s %15s %6s %6s %6s %9s\n", "robot", "mission", "i/n", "position", "sent", "recv", "rej",
              "heard");
  for (const auto& [id, h] : robots) {
    const auto& r = h.report;
    char pos[32], progress[32];
    std::snprintf(pos, sizeof pos, "(%.2f, %.2f)", r.position.x, r.position.y);
    std::snprintf(progress, sizeof progress, "%llu/%llu", static_cast<unsigned long long>(r.index),
                  static_cast<unsigned long long>(r.size));
    std::printf("%6u %-14s %9s %15s %6llu %6llu %6llu %7.1fs\n", id,
                r.root.empty() ? "(none)" : r.root.hex().substr(0, 12).c_str(), progress, pos,
                static_cast<unsigned long long>(r.proofs_sent), static_cast<unsigned long long>(r.proofs_received),
                static_cast<unsigned long long>(r.proofs_rejected),
                std::chrono::duration<double>(now - h.at).count());
  }
  if (robots.empty()) std::printf("(no robot heard yet)\n");
}

int RunStatus(const StatusOptions& o) {
  auto operator_key = ObserverOperatorKey(o.operator_key, o.credential_dir);
  if (!operator_key.ok()) {
    PrintError(operator_key.error());
    return 2;
  }
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  auto trust = SwarmTrust::Open(domain->participant(), *operator_key, o.net.domain);
  if (!trust.ok()) {
    PrintError(trust.error());
    return 1;
  }
  auto topic = dds::Topic<swarmproof_wire_RobotStatus>::Create(domain->participant());
  if (!topic.ok()) {
    PrintError(topic.error());
    return kExitUsage;
  }
  auto reader = dds::ContractReader(*topic);
  if (!reader.ok()) {
    PrintError(reader.error());
    return kExitUsage;
  }
  std::map<RobotId, Heard> robots;
  size_t garbled = 0;
  auto poll_for = [&](milliseconds span) {
    const auto end = Clock::now() + span;
    while (Clock::now() < end) {
      trust->Poll();
      // Only statuses sealed by an enrolled robot count; the rest are
      // forgeries, replays or garbage, and are only counted.
      if (auto batch = dds::TakeOpened(*reader, 256, trust->keyring(), trust->Me()); batch.ok()) {
        trust->Count(*batch);
        for (const auto& r : batch->messages) robots[r.message.robot] = {r.message, Clock::now()};
      }
      garbled = trust->refused();
      std::this_thread::sleep_for(milliseconds(20));
    }
  };
  if (o.wait_complete) {
    // Done when every robot heard holds every operation of its mission;
    // robots are heard for --listen-ms first, so that one early robot is not
    // taken for the whole swarm.
    const auto start = Clock::now();
    const auto deadline = start + milliseconds(o.timeout_ms);
    for (;;) {
      poll_for(milliseconds(100));
      const bool settled = Clock::now() - start >= milliseconds(o.listen_ms);
      const bool complete = !robots.empty() && std::all_of(robots.begin(), robots.end(), [](const auto& kv) {
        return kv.second.report.size > 0 && kv.second.report.index == kv.second.report.size;
      });
      if (settled && complete) {
        std::cout << "complete: " << robots.size() << " robot(s) hold all their mission's operations\n";
        return kExitOk;
      }
      if (Clock::now() >= deadline) {
        size_t done = 0;
        for (const auto& [id, h] : robots) done += h.report.size > 0 && h.report.index == h.report.size ? 1 : 0;
        PrintError("not complete within --timeout-ms " + std::to_string(o.timeout_ms) + ": " + std::to_string(done) +
                   " of " + std::to_string(robots.size()) + " robot(s) heard hold every operation");
        return kExitNegative;
      }
    }
  }
  const bool on_terminal = isatty(STDOUT_FILENO) == 1;
  if (o.once) {
    poll_for(milliseconds(o.listen_ms));
    const auto now = Clock::now();
    if (o.json) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& [id, h] : robots) rows.push_back(RowJson(h, now));
      std::cout << nlohmann::json{{"robots", rows}, {"refused", garbled}}.dump(2) << "\n";
    } else {
      PrintTable(robots, now);
      if (garbled > 0) std::printf("(%zu forged, replayed or garbled sample(s) dropped)\n", garbled);
    }
    return 0;
  }
  for (;;) {
    poll_for(milliseconds(1000));
    const auto now = Clock::now();
    // The redrawn table is for a terminal; a pipe gets one JSON line per
    // refresh, with the schema of --once --json.
    if (o.json || !on_terminal) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& [id, h] : robots) rows.push_back(RowJson(h, now));
      std::cout << nlohmann::json{{"robots", rows}, {"refused", garbled}}.dump() << std::endl;
    } else {
      std::printf("\033[H\033[2J");  // clear the terminal, then redraw
      std::printf("swarm on DDS domain %u, %zu robot(s); Ctrl-C to quit\n", o.net.domain, robots.size());
      PrintTable(robots, now);
      if (garbled > 0) std::printf("(%zu forged, replayed or garbled sample(s) dropped)\n", garbled);
      std::fflush(stdout);
    }
  }
}

}  // namespace

void RegisterStatusCommand(CLI::App& app) {
  auto so = std::make_shared<StatusOptions>();
  CLI::App* status = app.add_subcommand(
      "status", "Show the live swarm: one row per robot, refreshing (in a pipe: one JSON line per refresh)");
  status->add_flag("--once", so->once, "Listen once, print, exit");
  status->add_flag("--json", so->json, "JSON instead of a table");
  status->add_flag("--wait-complete", so->wait_complete,
                   "Exit 0 once every robot heard holds all n operations; 1 at --timeout-ms")
      ->excludes("--once");
  status->add_option("--timeout-ms", so->timeout_ms, "With --wait-complete: how long to wait")
      ->capture_default_str()
      ->check(CLI::Range(1, 7 * 24 * 3600 * 1000));
  status->add_option("--listen-ms", so->listen_ms, "With --once: how long to listen (with --wait-complete: at least)")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  status->add_option("--operator-key", so->operator_key,
                     "The operator's public key (PEM): only robots it enrolled are shown");
  status->add_option("--credential", so->credential_dir, "Or a credential directory, whose operator.pub is used");
  so->net.Add(status);
  OnRun(status, [so] { return RunStatus(*so); });
}

}  // namespace swarmproof::swarmctl
