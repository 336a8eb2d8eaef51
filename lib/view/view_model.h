// ViewModel: what `swarmctl view` shows, folded from the samples an observer
// can open (docs/view.md). Robots report themselves in signed RobotStatus
// samples (position, heading, i / n, controller state, counters and their
// latest proof exchanges as verifier); the bridge signs WorldStatus (tick,
// time). Nothing boxed reaches the view, so it never holds a colour, a cell
// reading or an action: labels come only from the plaintext mission, given
// by the operator in ArenaInfo.
//
// Deterministic: the state is a function of the samples applied, in order.
// Time is the swarm's (the bridge's clock, ms), never read: "now" is the
// latest time any sample carried. The live shell and the replay feed the same
// samples, so a replay to its end reaches the live view's final state.
#ifndef SWARMPROOF_VIEW_VIEW_MODEL_H_
#define SWARMPROOF_VIEW_VIEW_MODEL_H_

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace swarmproof::view {

using RobotNumber = uint32_t;

// One proof a robot judged as verifier, as its RobotStatus lists it.
struct StatusExchange {
  RobotNumber prover = 0;
  uint64_t index = 0;
  uint64_t at_ms = 0;
  bool accepted = false;
};

// The fields of one RobotStatus the view uses.
struct RobotSample {
  RobotNumber robot = 0;
  uint64_t time_ms = 0;  // the robot's clock (the bridge's once it has one)
  double x = 0;
  double y = 0;
  double theta = 0;
  uint64_t index = 0;
  uint64_t size = 0;
  uint32_t state = 0;  // 0 none, else Controller::State + 1 (StateName)
  uint64_t performed = 0;
  uint64_t proofs_sent = 0;
  uint64_t accepted = 0;
  uint64_t rejected = 0;
  uint64_t suspensions = 0;
  uint64_t messages_received = 0;
  uint64_t finished_ms = 0;  // 0: this robot did not perform the last operation
  uint32_t hash_bytes = 0;   // of the mission's digests (the root's length); 0 without a mission
  uint64_t exchanges_total = 0;
  std::vector<StatusExchange> exchanges;  // the latest, oldest first; the last is number exchanges_total
};

// The fields of one WorldStatus the view uses.
struct WorldSample {
  uint64_t tick = 0;
  uint64_t time_ms = 0;
  uint32_t robots = 0;
  uint32_t stopped = 0;
  bool time_cap_reached = false;
};

// A proof exchange drawn as a line from prover to verifier.
struct Exchange {
  RobotNumber prover = 0;
  RobotNumber verifier = 0;
  uint64_t index = 0;
  uint64_t at_ms = 0;
  bool accepted = false;
  bool operator==(const Exchange&) const = default;
};

// The exchanges of `s` not yet seen, given how many of this robot's were seen
// before (*seen_total, updated). A robot that restarted (its total went back)
// starts a new count.
std::vector<Exchange> NewExchanges(const RobotSample& s, uint64_t* seen_total);

// The arena as the operator knows it: its grid, the target, and, when known,
// the tasks and the maze's walls (labels only from the plaintext mission).
struct ArenaInfo {
  double side_m = 2.5;
  int cells = 5;
  int target_x = 2;
  int target_y = 2;
  bool maze = false;
  struct Task {
    int x = 0;
    int y = 0;
    std::string label;  // empty unless the mission's plaintext is held
  };
  struct Wall {
    int x = 0;
    int y = 0;
    uint64_t operation = 0;  // build order
  };
  std::vector<Task> tasks;
  std::vector<Wall> walls;         // planned (the mission's), empty without it
  std::vector<std::string> labels;  // operation k's label, empty without the mission
};
nlohmann::json ToJson(const ArenaInfo& a);

struct ViewConfig {
  uint64_t exchange_lifetime_ms = 3000;  // a line stays this long (swarm time)
  size_t trail_points = 600;             // kept per robot; the page fades them by age
  double trail_step_m = 0.01;            // a point is kept once the robot moved this far
  uint64_t rate_window_ms = 5000;        // messages per second over this much swarm time
};

// The controller state's name (lib/robot/controller.h), "none" for 0.
std::string_view StateName(uint32_t state);
inline constexpr uint32_t kStoppedState = 6;  // Controller::State::kStopped + 1

class ViewModel {
 public:
  explicit ViewModel(ArenaInfo arena, ViewConfig config = {});

  // A robot's status: its row, trail and counters; its new exchanges are
  // added (NewExchanges) unless `take_exchanges` is false (a replay adds the
  // recorded ones with AddExchange instead).
  void Apply(const RobotSample& s, bool take_exchanges = true);
  void Apply(const WorldSample& w);
  void AddExchange(const Exchange& e);

  uint64_t now_ms() const { return now_ms_; }

  struct Robot {
    RobotSample last;
    struct Point {
      uint64_t seq = 0;
      uint64_t t_ms = 0;
      double x = 0;
      double y = 0;
    };
    std::deque<Point> trail;
    uint64_t exchanges_seen = 0;
  };
  const std::map<RobotNumber, Robot>& robots() const { return robots_; }
  // Live exchanges (not yet expired at now_ms()), oldest first.
  const std::deque<Exchange>& exchanges() const { return exchanges_; }

  struct Counters {
    uint64_t time_ms = 0;
    uint64_t tick = 0;
    std::optional<uint64_t> finished_ms;  // F_t, once a robot performed the last operation
    uint64_t proofs_accepted = 0;
    uint64_t proofs_rejected = 0;
    uint64_t ac_bytes = 0;  // proofs accepted x (log2 n_hat + 2) x |H| (metrics/communication.h)
    std::optional<double> ie;  // Shannon equitability of operations performed
    double messages_per_s = 0;  // received by robots, over the last rate_window_ms
    uint64_t robots_complete = 0;
    bool time_cap_reached = false;
  };
  Counters counters() const;

  // The whole state, trails included (what a new page starts from).
  // Positions are integer millimetres (x_mm, y_mm; trail points [robot,
  // t_ms, x_mm, y_mm]), headings integer milliradians (theta_mrad).
  nlohmann::json Snapshot() const;
  // The state without trails, plus the trail points after *cursor (updated):
  // what a page that has the earlier ones needs.
  nlohmann::json Frame(uint64_t* cursor) const;
  // The final facts a replay must reach, for comparing two views: per robot
  // i / n and counters, and the swarm's counters. No trails, no exchanges.
  nlohmann::json Summary() const;

 private:
  void Advance(uint64_t t_ms);
  nlohmann::json State() const;

  ArenaInfo arena_;
  ViewConfig config_;
  std::map<RobotNumber, Robot> robots_;
  std::deque<Exchange> exchanges_;
  WorldSample world_;
  uint64_t now_ms_ = 0;
  uint64_t next_seq_ = 1;
  std::deque<std::pair<uint64_t, uint64_t>> message_totals_;  // (time, sum of messages_received)
};

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_VIEW_MODEL_H_
