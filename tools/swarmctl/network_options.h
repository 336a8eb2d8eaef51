// The DDS network options of swarmctl's commands that join a live swarm
// (push, status, inject, view): the domain, and loopback unless told
// otherwise.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_NETWORK_OPTIONS_H_
#define SWARMPROOF_TOOLS_SWARMCTL_NETWORK_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "platform/command_line.h"
#include "platform/dds/config.h"
#include "platform/dds/entities.h"
#include "util/result.h"

namespace swarmproof::swarmctl {

struct NetworkOptions {
  uint32_t domain = 0;
  std::string interface = "lo";
  bool multicast = false;
  std::vector<std::string> peers;

  // `required`: --domain must be given (or SWARMPROOF_DOMAIN set).
  CLI::Option* Add(CLI::App* cmd, bool required = true) {
    CLI::Option* d = cmd->add_option("--domain", domain, "DDS domain id of the swarm")
                         ->required(required)
                         ->envname("SWARMPROOF_DOMAIN")
                         ->check(UnsignedRange(0, 232));
    cmd->add_option("--interface", interface, "Network interface for DDS (default lo)");
    cmd->add_flag("--multicast", multicast, "Multicast discovery on --interface (real LANs only)");
    cmd->add_option("--peer", peers, "Unicast discovery address (repeat)");
    return d;
  }
  Result<dds::Domain> Open() const {
    dds::NetworkConfig c;
    c.interface = interface;
    c.multicast = multicast;
    if (!peers.empty()) c.peers = peers;
    else if (multicast) c.peers.clear();
    auto d = dds::Domain::Create(domain, c);
    if (!d.ok()) return Error{"DDS domain " + std::to_string(domain) + ": " + d.error()};
    return d;
  }
};

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_NETWORK_OPTIONS_H_
