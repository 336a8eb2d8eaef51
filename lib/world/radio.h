// The radio rule: who hears a message a robot sends. One rule for every
// place a swarm's messages travel between robots: the in-process runner's
// bus (lib/sim/swarm_sim.h), the sim-bridge's radio (sim-bridge/
// radio_relay.h) and a daemon's profile loss (daemon/swarmd/peer_link.h).
//
//  - Range: a message sent from p is heard by every other robot whose
//    position q has std::hypot(q - p) <= C_range, the bound included (the
//    paper's C_range); the sender never hears itself.
//  - Loss: each delivery of a lossy message is lost with the profile's
//    probability; every message is lossy, or beacons only.
//  - Order: a message sent at tick t is heard at t + 1, in the order sent.
//
// Pure: positions and draws are the caller's.
#ifndef SWARMPROOF_WORLD_RADIO_H_
#define SWARMPROOF_WORLD_RADIO_H_

#include <cmath>

namespace swarmproof::world {

// Whether a receiver at offset (dx, dy) from the sender is out of range:
// std::hypot(dx, dy) > range, without hypot where the squared distance is
// clearly on one side (hypot is slow, and a bus asks this of every candidate
// of every message). Within a relative 1e-9 of the bound, where the squared
// form might round the other way, hypot decides, so the answer is hypot's,
// exactly.
inline bool OutOfRange(double dx, double dy, double range) {
  const double d2 = dx * dx + dy * dy;
  const double lo = range * (1 - 1e-9), hi = range * (1 + 1e-9);
  if (d2 < lo * lo) return false;
  if (d2 > hi * hi) return true;
  return std::hypot(dx, dy) > range;
}

// Whether a delivery of a message may be lost: every message, or with
// `beacons_only` beacons alone.
inline bool Lossy(bool is_beacon, bool beacons_only) { return !beacons_only || is_beacon; }

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_RADIO_H_
