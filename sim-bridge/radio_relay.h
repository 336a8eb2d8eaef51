// RadioRelay: the bridge's radio (sim-bridge --radio-range; swarmd --radio
// bridge). The beacons, queries and replies robots put in their commands of
// one round (lockstep: tick t; real time: since the last Perceptions) go,
// in the Perceptions of the next round, to the other robots within range of
// where their senders were when the bridge took them, a query only to its
// addressee: a message sent at t arrives at t + 1, as the in-process bus
// delivers (lib/sim/swarm_sim.h).
//
// Only what the commanding robot vouches for is kept: beacons it signed
// (checked here as well as by every receiver, so that no one can use the
// bridge to spread another's beacon, or a forged one), and queries and
// replies that name it as their sender and carry its credential's serial
// (their MACs are for their receivers: the bridge holds no link key of two
// robots).
//
// Owns: this round's messages and the next round's, each with its sender
// and where the sender was; the counters; its log limiter.
// May touch: the keyring it is handed (beacons' signatures).
#ifndef SWARMPROOF_SIM_BRIDGE_RADIO_RELAY_H_
#define SWARMPROOF_SIM_BRIDGE_RADIO_RELAY_H_

#include <cstdint>
#include <vector>

#include "platform/dds/sealed_codec.h"
#include "trust/seal.h"
#include "util/rate_limit.h"

namespace swarmproof::bridge {

// The radio's counters, for the log and the record.
struct RadioCounters {
  uint64_t taken = 0;       // beacons, queries and replies taken from commands and checked
  uint64_t refused = 0;     // not the commanding robot's (see RadioRelay), or garbled
  uint64_t delivered = 0;   // (message, robot in range) pairs passed on
  uint64_t overflowed = 0;  // pairs left out: a Perception carries at most kMaxHeard* of each kind
};

class RadioRelay {
 public:
  // `range_m` 0: no radio. REQUIRES: `keyring` outlives the relay.
  RadioRelay(double range_m, Keyring* keyring) : range_m_(range_m), keyring_(keyring) {}

  bool on() const { return range_m_ > 0; }
  double range_m() const { return range_m_; }
  const RadioCounters& counters() const { return counters_; }

  // Keeps, for the next round, what `sample` carries, a command that opened
  // as robot `id`'s (credential `serial`), robot number `index`, at (x, y).
  void Take(const swarmproof_wire_MotionCommand& sample, RobotId id, size_t index, uint64_t serial, double x,
            double y, const dds::Receiver& me, uint64_t now_ms);
  // Starts a round of Perceptions: what was taken since the last one goes out.
  void NextRound();
  // What robot `id` (number `index`) at (x, y) hears this round, into
  // `heard` (cleared first).
  void Gather(size_t index, RobotId id, double x, double y, dds::Radio* heard);

 private:
  template <typename Message>
  struct Relayed {
    size_t sender = 0;
    double x = 0;
    double y = 0;
    dds::Sealed<Message> message;
  };
  struct Round {
    std::vector<Relayed<Beacon>> beacons;
    std::vector<Relayed<ProofQuery>> queries;
    std::vector<Relayed<ProofReply>> replies;
  };

  double range_m_;
  Keyring* keyring_;
  Round next_;
  Round now_;
  RadioCounters counters_;
  RateLimiter log_;
};

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_RADIO_RELAY_H_
