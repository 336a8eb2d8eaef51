// MessageBus: the in-process runner's radio. Robots' peer messages go to
// every other robot within C_range of where the sender was when it sent
// them, by world/radio.h's rule (the sim-bridge's radio and swarmd's profile
// loss follow the same rule): a message sent at tick t is delivered at t + 1
// (later with the delay probability, one more tick per draw), in the order
// sent; each delivery of a lossy message is lost with the drop probability.
//
// Deterministic: one random stream of its own, seeded by the run's seed,
// drawn in a fixed order (each delivery's loss, in sending order and
// receivers in index order; then each sent message's delay), so the same
// seed gives the same deliveries.
//
// Owns: the messages in flight, this tick's deliveries, one inbox per robot
// (pointing into the deliveries), the neighbour grid of receivers, the
// counters.
#ifndef SWARMPROOF_SIM_MESSAGE_BUS_H_
#define SWARMPROOF_SIM_MESSAGE_BUS_H_

#include <cstdint>
#include <vector>

#include "sync/messages.h"
#include "util/rng.h"
#include "world/neighbour_grid.h"
#include "world/world.h"

namespace swarmproof {

class MessageBus {
 public:
  struct Config {
    size_t robots = 0;
    double range_m = 0;  // C_range; infinite or negative: every robot hears every message
    double arena_side_m = 0;
    double drop_probability = 0;
    bool drop_beacons_only = false;
    double delay_probability = 0;
    uint64_t seed = 0;
  };
  struct Counters {
    uint64_t messages_dropped = 0;
    uint64_t deliveries_in_range = 0;  // (message, receiver in range) pairs the bus tried
    uint64_t lossy_deliveries = 0;     // of those, the ones the loss applied to
  };

  explicit MessageBus(const Config& config);

  // Delivers what is due at `w`'s tick into the inboxes (emptied first), to
  // the robots within range of where each message's sender was.
  void Deliver(const world::World& w);
  // What robot `r` received this tick. The pointers stay valid until the
  // next Deliver; the robot may take the vector and give it back (its
  // buffer is reused).
  std::vector<const PeerMessage*>& inbox(size_t r) { return inbox_[r]; }
  // Sends `m`, from robot `sender` at `from`, during tick `tick`.
  void Send(PeerMessage m, const Position& from, size_t sender, uint64_t tick);

  const Counters& counters() const { return counters_; }

 private:
  struct InFlight {
    PeerMessage message;
    Position from;
    size_t sender;
    uint64_t deliver_tick;
  };

  Config config_;
  bool range_is_finite_;
  world::Rng rng_;
  std::vector<InFlight> in_flight_;
  // The messages delivered this tick. Every receiver's inbox points into it,
  // so it stays untouched until the robots have stepped.
  std::vector<InFlight> delivering_;
  std::vector<std::vector<const PeerMessage*>> inbox_;
  std::vector<uint32_t> near_;
  // Receivers by cell of C_range: a query touches 3 x 3 cells. Cells of the
  // world's own grid (sensing reach) would be ~40 times as many to visit.
  world::NeighbourGrid grid_;
  Counters counters_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_SIM_MESSAGE_BUS_H_
