// The view's part of a run record (run.json's "view"), kept compact, and the
// timeline a replay folds from it.
//
//   "view": {"format": "swarmproof-view-record/1",
//            "arena":  ArenaInfo without labels (view_model.h),
//            "robots": [[t_ms, robot, x_mm, y_mm, theta_mrad, i, n, state, performed,
//                        sent, accepted, rejected, suspensions, messages, finished_ms,
//                        hash_bytes], ...],
//            "exchanges": [[at_ms, prover, verifier, index, accepted 0|1], ...],
//            "world": [[t_ms, tick, robots, stopped, time_cap 0|1], ...]}
//
// Integers only (millimetres, milliradians). A robot's status is kept when
// anything but its pose changed, when it moved 2 cm or turned 0.05 rad, or
// every keep_every_ms of swarm time otherwise; a WorldStatus when `stopped`
// or the cap changed, or every world_every_ms. Every exchange is kept (each
// status names each one until 16 later ones push it out).
#ifndef SWARMPROOF_VIEW_VIEW_RECORD_H_
#define SWARMPROOF_VIEW_VIEW_RECORD_H_

#include <cstdint>
#include <map>
#include <optional>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/result.h"
#include "view/view_model.h"

namespace swarmproof::view {

inline constexpr const char* kViewRecordFormat = "swarmproof-view-record/1";

struct RecordPolicy {
  uint64_t keep_every_ms = 5000;  // a robot standing still (a maze's builders) costs a row per 5 s
  uint64_t world_every_ms = 1000;
  double move_m = 0.02;
  double turn_rad = 0.05;
};

class Recorder {
 public:
  explicit Recorder(ArenaInfo arena, RecordPolicy policy = {});
  void Add(const RobotSample& s);
  void Add(const WorldSample& w);
  nlohmann::json ToJson() const;
  size_t robot_rows() const { return robots_.size(); }
  size_t exchange_rows() const { return exchanges_.size(); }

 private:
  ArenaInfo arena_;
  RecordPolicy policy_;
  struct Last {
    RobotSample kept;
    std::optional<RobotSample> pending;  // the latest, when not kept: written at the end
    uint64_t exchanges_seen = 0;
  };
  std::map<RobotNumber, Last> last_;
  std::optional<WorldSample> last_world_;
  nlohmann::json robots_ = nlohmann::json::array();
  nlohmann::json exchanges_ = nlohmann::json::array();
  nlohmann::json world_ = nlohmann::json::array();
};

// One event of a timeline, at its swarm time.
struct TimelineEvent {
  uint64_t t_ms = 0;
  std::variant<RobotSample, Exchange, WorldSample> what;
};

struct Timeline {
  ArenaInfo arena;
  std::vector<TimelineEvent> events;  // in time order (stable for equal times)
  uint64_t end_ms() const { return events.empty() ? 0 : events.back().t_ms; }
};

// Reads a record's "view" object. Fails, naming the field, on anything
// malformed; labels are never in a record (they come from --mission).
Result<Timeline> ReadTimeline(const nlohmann::json& view);

// Applies the events from number `from` on with t_ms <= until_ms to `model`
// (exchanges as recorded). Returns the number of the first event not
// applied: the `from` of the next call, while time only goes forward.
size_t FoldTimeline(const Timeline& t, uint64_t until_ms, ViewModel* model, size_t from = 0);

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_VIEW_RECORD_H_
