// NetworkConfig: which network a swarmd's DDS domain may use, and the Cyclone
// DDS configuration fragment that enforces it.
//
// The default is loopback only: interface "lo", no multicast, unicast
// discovery of the peers on 127.0.0.1. With no configuration at all Cyclone
// would pick the first multicast-capable non-loopback interface and multicast
// on it, so every domain this code creates is built from CycloneConfigXml()
// (see Domain in platform/dds/entities.h), and another interface is used only when
// the caller sets one here.
//
// Running robots on a real WiFi or LAN interface, one swarmd per robot:
//   - with multicast (simplest, when the network passes it): set
//       interface = "wlan0" (the name `ip link` shows, or the interface's
//       address), multicast = true, peers = {}
//     Discovery then multicasts on that interface only.
//   - without multicast (many WiFi access points drop or rate-limit it): set
//       interface = "wlan0", multicast = false,
//       peers = {"192.168.1.11", "192.168.1.12", ...}
//     listing every robot's address (a robot may list itself). Each host runs
//     at most max_participants DDS participants; raise it for more daemons
//     per host (ports are 7400 + 250 x domain + 10 + 2 x index, so at most
//     120 fit in one domain's port range).
//   - lease_ms shortens how long a crashed robot is still believed present
//     (Cyclone's default lease is 10 s).
// All robots must use the same domain id.
//
// Invariant: CycloneConfigXml() never returns XML built from a string it did
// not validate; it refuses, with the reason, rather than escape.
#ifndef SWARMPROOF_PLATFORM_DDS_CONFIG_H_
#define SWARMPROOF_PLATFORM_DDS_CONFIG_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "util/result.h"

namespace swarmproof::dds {

// The loopback peer list, which NetworkConfig defaults to. With multicast on,
// this exact list counts as "no peers given" (see CycloneConfigXml).
inline const std::vector<std::string>& LoopbackPeers() {
  static const std::vector<std::string> peers = {"127.0.0.1"};
  return peers;
}

struct NetworkConfig {
  // A network interface name ("lo", "wlan0") or the address of one.
  std::string interface = "lo";
  // Multicast discovery and data on `interface`. Off by default: loopback
  // traffic stays unicast to 127.0.0.1.
  bool multicast = false;
  // Unicast discovery addresses (IP or host name, optionally ":port").
  std::vector<std::string> peers = LoopbackPeers();
  // Cyclone's MaxAutoParticipantIndex: how many participants one host may run
  // in this domain. Cyclone's own default (9) allows only about 10 processes.
  int max_participants = 120;
  // Participant lease duration; Cyclone's default (10 s) when unset.
  std::optional<int> lease_ms;
  // Cyclone's Internal/HeartbeatInterval: how often a reliable writer with
  // unacknowledged data asks its readers to acknowledge (it backs off from
  // there); 100 ms is Cyclone's default. Without multicast each heartbeat is
  // a datagram per matched reader and each answer another, so a swarm's
  // all-to-all writers cost N datagrams a round: with 64 daemons on 2 cores
  // at 100 ms those storms starved the very acknowledgements they asked
  // for, and the bridge took 22 to 26 s to match its robots (under a second
  // at 1 s). HeartbeatMsForSwarm scales it with the swarm.
  int heartbeat_interval_ms = 100;
};

// The heartbeat interval for a swarm of `participants` on one network: 10 ms
// per participant, so that a writer's heartbeat datagrams per second stay
// about the same whatever the swarm's size, within [100 ms, 1 s] (Cyclone's
// default for small swarms; at most 1 s, since a lost last sample waits for
// the next heartbeat). docs/scale.md, "The DDS swarm", has the figures.
inline int HeartbeatMsForSwarm(size_t participants) {
  const size_t ms = 10 * participants;
  return ms < 100 ? 100 : ms > 1000 ? 1000 : static_cast<int>(ms);
}

// The lease for a swarm of `participants`: Cyclone's 10 s up to 16, then
// 600 ms per participant. A participant announces itself (SPDP, to every
// port of the peer list) and asserts its liveliness (a participant message
// to every other participant, acknowledged) every 0.8 lease, so at a fixed
// lease what each daemon sends and hears for them grows with the swarm: at
// 100 robots, 50 datagrams a second each, more than its perceptions and
// commands in real time x2 (docs/scale.md). A crashed peer is
// then noticed after the longer lease; nothing in a lockstep run waits on
// that (the bridge has its own answer deadline).
inline int LeaseMsForSwarm(size_t participants) {
  const size_t ms = 600 * participants;
  return ms < 10000 ? 10000 : ms > 3600000 ? 3600000 : static_cast<int>(ms);
}

// The Cyclone XML fragment (children of <Domain>, no wrapper) for `config`,
// as dds_create_domain() accepts it. For the defaults:
//   <General><Interfaces><NetworkInterface name="lo"/></Interfaces>
//   <AllowMulticast>false</AllowMulticast></General><Discovery>
//   <ParticipantIndex>auto</ParticipantIndex>
//   <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
//   <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
//   <Sizing><ReceiveBufferSize>64KiB</ReceiveBufferSize>
//   <ReceiveBufferChunkSize>16KiB</ReceiveBufferChunkSize></Sizing>
//   <Internal><HeartbeatInterval>100ms</HeartbeatInterval></Internal>
// With multicast = true, AllowMulticast is true and Peers is written only when
// peers differs from LoopbackPeers().
// Refuses an empty interface, an interface or peer with a character outside
// [A-Za-z0-9._:%@-] (peers may also use [ and ] for IPv6), no multicast and
// no peers, max_participants outside [1, 120], lease_ms outside
// [100, 3600000] and heartbeat_interval_ms outside [10, 10000].
Result<std::string> CycloneConfigXml(const NetworkConfig& config);

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_CONFIG_H_
