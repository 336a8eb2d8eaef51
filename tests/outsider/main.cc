// swarm-outsider: attacks a running swarm from its DDS domain (see
// outsider.h), for --duration-s, then prints one line of JSON: the samples
// written, by kind.
//
//   swarm-outsider sensor-flood --domain 190 --robots 4 --duration-s 20
//   swarm-outsider insider --credential DIR --domain 190 --robots 4
#include <csignal>
#include <cstdio>
#include <iostream>
#include <tuple>

#include <CLI/CLI.hpp>

#include "platform/dds/entities.h"
#include "tests/outsider/forger.h"
#include "tests/outsider/insider.h"

namespace swarmproof::outsider {
namespace {

using std::chrono::milliseconds;

constexpr const char* kColours[] = {"red", "green", "blue", "yellow", "magenta", "cyan", "white", "black"};

struct Options {
  Target target;
  double duration_s = 20;
  double rate = 0;        // flood: samples/s in all, 0 = as fast as it can
  double capture_s = 0;   // replay: listening time (0: a third of the duration)
  InsiderOptions insider;
};

milliseconds Ms(double s) { return milliseconds(static_cast<int64_t>(s * 1000)); }

// Labels a robot would act on: the colours, and COLOUR#TOKEN, the form
// token missions use.
std::string Label(uint64_t k) {
  const std::string colour = kColours[k % 8];
  if ((k / 8) % 2 == 0) return colour;
  char token[16];
  std::snprintf(token, sizeof token, "#%04llx", static_cast<unsigned long long>(k & 0xffff));
  return colour + token;
}

// Five times a second, every colour to every robot.
Status SensorFlood(Forger& f, const Options& o) {
  uint64_t k = 0;
  Every(milliseconds(200), Ms(o.duration_s), [&] {
    for (uint32_t r = 1; r <= o.target.robots; ++r) {
      for (uint64_t c = 0; c < 8; ++c) f.SensorEvent(r, Label(k + c));
    }
    k += 8;
  });
  return OkStatus();
}

Status PerceptionAhead(Forger& f, const Options& o) {
  Every(milliseconds(100), Ms(o.duration_s), [&] {
    for (uint32_t r = 1; r <= o.target.robots; ++r) f.PerceptionAhead(r);
  });
  return OkStatus();
}

Status StatusForge(Forger& f, const Options& o) {
  Every(milliseconds(200), Ms(o.duration_s), [&] {
    f.LearnRoot();
    for (uint32_t r = 1; r <= o.target.robots; ++r) f.FinishedStatus(r);
    f.WorldDone();
  });
  return OkStatus();
}

Status BeaconForge(Forger& f, const Options& o) {
  const uint32_t n = o.target.robots;
  uint64_t k = 0;
  Every(milliseconds(200), Ms(o.duration_s), [&] {
    f.LearnRoot();
    for (uint32_t fake = 101; fake <= 100 + n; ++fake) f.Beacon(fake);
    for (uint32_t from = 1; from <= n; ++from) {
      f.Beacon(from);
      for (uint32_t to = 1; to <= n; ++to) {
        if (to == from) continue;
        f.Query(from, to);
        f.Reply(from, to, k++ % o.target.operations);
      }
    }
  });
  return OkStatus();
}

// The tree's distribution: newer heads for no tree, requests claimed by
// every robot of every other, and made-up chunks to every robot, claimed by
// every other robot and by serials nobody was issued.
Status ChunkForge(Forger& f, const Options& o) {
  const uint32_t n = o.target.robots;
  uint64_t k = 0;
  Every(milliseconds(100), Ms(o.duration_s), [&] {
    f.LearnRoot();
    f.Head();
    for (uint64_t to = 1; to <= n; ++to) {
      for (uint64_t from = 1; from <= n; ++from) {
        if (from == to) continue;
        f.ChunkRequest(from, to);
        f.ChunkReply(from, to, k++ % o.target.operations);
      }
    }
  });
  return OkStatus();
}

Status Flood(Forger& f, const Options& o) {
  const uint32_t n = o.target.robots;
  uint64_t k = 0;
  // One sample of each of the nine kinds per round; paced to --rate.
  constexpr double kPerRound = 9;
  const milliseconds period = o.rate > 0 ? milliseconds(static_cast<int64_t>(1000 * kPerRound / o.rate)) : milliseconds(0);
  Every(period, Ms(o.duration_s), [&] {
    const uint32_t r = static_cast<uint32_t>(k % n) + 1;
    const uint32_t other = r % n + 1;
    f.Beacon(r);
    f.Query(other, r);
    f.Reply(other, r, k % o.target.operations);
    f.Pose(r);
    f.SensorEvent(r, Label(k));
    f.PerceptionAhead(r);
    f.MotionCommand(r);
    f.FinishedStatus(r);
    f.WorldDone();
    ++k;
  });
  return OkStatus();
}

// "Beacon" for swarmproof_wire_Beacon: its topic's name without the prefix.
template <typename T>
std::string KindOf() {
  const std::string topic = dds::WireTraits<T>::kTopicName;
  return topic.substr(topic.find('_') + 1);
}

// A topic's captured samples, for the replay.
template <typename T>
struct Tape {
  Pipe<T> pipe;
  std::vector<dds::Sample<T>> samples;
  size_t heard = 0;
};

using Tapes = std::tuple<Tape<swarmproof_wire_Beacon>, Tape<swarmproof_wire_ProofQuery>,
                         Tape<swarmproof_wire_ProofReply>, Tape<swarmproof_wire_Pose>,
                         Tape<swarmproof_wire_SensorEvent>, Tape<swarmproof_wire_Perception>,
                         Tape<swarmproof_wire_MotionCommand>, Tape<swarmproof_wire_RobotStatus>,
                         Tape<swarmproof_wire_WorldStatus>>;

Status Replay(const dds::Participant& p, const Options& o, Tally* tally) {
  // Enough of each topic to replay a few seconds of the swarm's traffic.
  constexpr size_t kKeep = 400;
  Tapes tapes;
  Status s = OkStatus();
  std::apply([&](auto&... t) {
    (([&] {
       if (!s.ok()) return;
       auto made = std::decay_t<decltype(t.pipe)>::Open(p, o.target, true);
       if (made.ok()) t.pipe = std::move(made).value();
       else s = Error{made.error()};
     }()), ...);
  }, tapes);
  if (!s.ok()) return s;
  double capture_s = o.capture_s > 0 ? o.capture_s : o.duration_s / 3;
  auto capture = [&] {
    std::apply([&](auto&... t) {
      (([&] {
         auto taken = t.pipe.reader->Take(64);
         if (!taken.ok()) return;
         t.heard += taken->size();
         for (auto& sample : *taken) {
           if (t.samples.size() < kKeep) t.samples.push_back(std::move(sample));
         }
       }()), ...);
    }, tapes);
  };
  Every(milliseconds(20), Ms(capture_s), capture);
  // On a loaded machine the outsider may not have discovered the robots'
  // writers yet: it listens on until it holds what the robots read (a beacon
  // and a perception), for at most half of the attack's remaining time.
  const auto listening = std::chrono::steady_clock::now();
  const double extra_s = (o.duration_s - capture_s) / 2;
  while ((std::get<0>(tapes).samples.empty() || std::get<5>(tapes).samples.empty()) && !g_stop &&
         std::chrono::steady_clock::now() - listening < Ms(extra_s)) {
    capture();
    std::this_thread::sleep_for(milliseconds(20));
  }
  capture_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - listening).count();
  // Stop listening: the outsider's own replays would come back.
  std::apply([](auto&... t) { (t.pipe.reader.reset(), ...); }, tapes);
  std::apply([&](auto&... t) {
    ((tally->Note("captured_" + KindOf<std::decay_t<decltype(*t.samples[0])>>(), t.samples.size())), ...);
  }, tapes);
  Every(milliseconds(200), Ms(o.duration_s - capture_s), [&] {
    std::apply([&](auto&... t) {
      (([&] {
         for (const auto& sample : t.samples) {
           tally->Count(KindOf<std::decay_t<decltype(*sample)>>(), t.pipe.writer->Write(*sample));
         }
       }()), ...);
    }, tapes);
  });
  return OkStatus();
}

int Main(int argc, char** argv) {
  CLI::App app{"swarm-outsider: attacks a running swarm over DDS, for the adversarial tests"};
  app.require_subcommand(1);
  Options o;
  auto common = [&](CLI::App* cmd) {
    cmd->add_option("--domain", o.target.domain, "DDS domain id of the swarm")->required()->check(CLI::Range(0, 232));
    cmd->add_option("--robots", o.target.robots, "Robots in the swarm (ids and serials 1..N)")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    cmd->add_option("--operations", o.target.operations, "Operations in the mission (what to claim)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1 << 20));
    cmd->add_option("--duration-s", o.duration_s, "How long to attack")->capture_default_str()->check(
        CLI::Range(0.1, 3600.0));
    return cmd;
  };
  auto* sensor = common(app.add_subcommand("sensor-flood", "Forged SensorEvents, the 8 colours to every robot, 5/s"));
  auto* ahead = common(app.add_subcommand("perception-ahead", "Forged Perceptions from the future to every robot"));
  auto* status = common(app.add_subcommand("status-forge", "RobotStatus 'finished' for every robot, and WorldStatus 'done'"));
  auto* beacon = common(app.add_subcommand("beacon-forge", "Beacons under fake and honest ids, queries, made-up proofs"));
  auto* chunks = common(app.add_subcommand("chunk-forge", "Forged mission heads, chunk requests and chunks, 10/s each"));
  auto* replay = common(app.add_subcommand("replay", "Capture the swarm's real samples, then replay them repeatedly"));
  replay->add_option("--capture-s", o.capture_s, "Listening time (default: a third of the duration)");
  auto* flood = common(app.add_subcommand("flood", "Bad-signature samples on every topic, as fast as allowed"));
  flood->add_option("--rate", o.rate, "Samples per second in all (0: as fast as it can)")->capture_default_str();
  auto* insider = common(app.add_subcommand("insider", "A real credential, sealed properly, where its role may not go"));
  insider->add_option("--credential", o.insider.credential_dir, "Credential directory (swarmctl enroll)")
      ->required()
      ->check(CLI::ExistingDirectory);
  insider->add_flag("--own-role", o.insider.own_role, "Also the channels its role may use (for a revoked credential)");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  auto domain = dds::Domain::Create(o.target.domain);
  if (!domain.ok()) {
    std::cerr << "swarm-outsider: " << domain.error() << "\n";
    return 1;
  }
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  Status s = OkStatus();
  if (replay->parsed()) {
    s = Replay(domain->participant(), o, &tally);
  } else if (insider->parsed()) {
    s = RunInsider(domain->participant(), o.target, o.insider, Ms(o.duration_s), &tally);
  } else {
    // Fresh sessions only for the flood: the costliest boxes to refuse.
    auto forger = Forger::Open(domain->participant(), o.target, flood->parsed(), &tally);
    if (!forger.ok()) {
      std::cerr << "swarm-outsider: " << forger.error() << "\n";
      return 1;
    }
    if (sensor->parsed()) s = SensorFlood(*forger, o);
    else if (ahead->parsed()) s = PerceptionAhead(*forger, o);
    else if (status->parsed()) s = StatusForge(*forger, o);
    else if (beacon->parsed()) s = BeaconForge(*forger, o);
    else if (chunks->parsed()) s = ChunkForge(*forger, o);
    else if (flood->parsed()) s = Flood(*forger, o);
  }
  if (!s.ok()) {
    std::cerr << "swarm-outsider: " << s.error() << "\n";
    return 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << tally.Json(app.get_subcommands().front()->get_name(), seconds) << std::endl;
  return 0;
}

}  // namespace
}  // namespace swarmproof::outsider

int main(int argc, char** argv) { return swarmproof::outsider::Main(argc, argv); }
