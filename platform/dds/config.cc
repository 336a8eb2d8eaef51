#include "platform/dds/config.h"

#include <cstdio>
#include <string_view>

namespace swarmproof::dds {
namespace {

// Cyclone's MaxAutoParticipantIndex must keep every participant's ports
// inside its domain's block of 250 (see config.h).
constexpr int kMaxParticipantsPerHost = 120;
constexpr int kMinLeaseMs = 100;
constexpr int kMaxLeaseMs = 3'600'000;
constexpr int kMinHeartbeatMs = 10;
constexpr int kMaxHeartbeatMs = 10'000;
// Linux interface names are at most 15 bytes, but an address may stand in.
constexpr size_t kMaxNameLength = 253;

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '-' || c == ':' || c == '%' || c == '@';
}

// Accepting only these characters means the value can be put inside an XML
// attribute without escaping: there is no <, >, &, " or ' to escape.
Status CheckName(std::string_view what, std::string_view value, bool allow_brackets) {
  if (value.empty()) return Error{std::string(what) + " is empty"};
  if (value.size() > kMaxNameLength) {
    return Error{std::string(what) + " is longer than " + std::to_string(kMaxNameLength) + " characters"};
  }
  for (size_t i = 0; i < value.size(); ++i) {
    const char c = value[i];
    if (IsNameChar(c) || (allow_brackets && (c == '[' || c == ']'))) continue;
    std::string shown(1, c);
    if (c < 0x21 || c > 0x7e) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      shown = hex;
    }
    // The value itself is not echoed: it may hold a newline or worse.
    return Error{std::string(what) + " has a character not allowed, '" + shown + "', at position " + std::to_string(i)};
  }
  return OkStatus();
}

}  // namespace

Result<std::string> CycloneConfigXml(const NetworkConfig& config) {
  if (Status s = CheckName("network interface", config.interface, false); !s.ok()) return Error{s.error()};
  for (const std::string& peer : config.peers) {
    if (Status s = CheckName("peer address", peer, true); !s.ok()) return Error{s.error()};
  }
  if (config.max_participants < 1 || config.max_participants > kMaxParticipantsPerHost) {
    return Error{"max_participants " + std::to_string(config.max_participants) + " is not in [1, " +
                 std::to_string(kMaxParticipantsPerHost) + "]"};
  }
  if (config.lease_ms && (*config.lease_ms < kMinLeaseMs || *config.lease_ms > kMaxLeaseMs)) {
    return Error{"lease_ms " + std::to_string(*config.lease_ms) + " is not in [" + std::to_string(kMinLeaseMs) + ", " +
                 std::to_string(kMaxLeaseMs) + "]"};
  }
  if (config.heartbeat_interval_ms < kMinHeartbeatMs || config.heartbeat_interval_ms > kMaxHeartbeatMs) {
    return Error{"heartbeat_interval_ms " + std::to_string(config.heartbeat_interval_ms) + " is not in [" +
                 std::to_string(kMinHeartbeatMs) + ", " + std::to_string(kMaxHeartbeatMs) + "]"};
  }
  // With multicast, the loopback default would make every robot also probe
  // 127.0.0.1, which finds only itself: treat it as "no peers given".
  const bool write_peers = config.multicast ? config.peers != LoopbackPeers() : true;
  if (!config.multicast && config.peers.empty()) {
    return Error{"no multicast and no peers: no participant could ever be discovered"};
  }

  std::string xml;
  xml += "<General><Interfaces><NetworkInterface name=\"";
  xml += config.interface;
  xml += "\"/></Interfaces><AllowMulticast>";
  xml += config.multicast ? "true" : "false";
  xml += "</AllowMulticast></General>";
  xml += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>";
  xml += std::to_string(config.max_participants);
  xml += "</MaxAutoParticipantIndex>";
  if (write_peers && !config.peers.empty()) {
    xml += "<Peers>";
    for (const std::string& peer : config.peers) {
      xml += "<Peer address=\"";
      xml += peer;
      xml += "\"/>";
    }
    xml += "</Peers>";
  }
  if (config.lease_ms) {
    xml += "<LeaseDuration>";
    xml += std::to_string(*config.lease_ms);
    xml += "ms</LeaseDuration>";
  }
  xml += "</Discovery>";
  // Cyclone's receive buffers: 64 KiB blocks of 16 KiB chunks (a chunk
  // holds a datagram of up to 14,720 B; a sample larger than a block spans
  // blocks) instead of 1 MiB blocks of 128 KiB. A daemon that fetched a
  // 10^6-operation tree in chunks held 2.4 to 2.9 MiB less (docs/scale.md,
  // "Tree distribution").
  xml += "<Sizing><ReceiveBufferSize>64KiB</ReceiveBufferSize><ReceiveBufferChunkSize>16KiB</ReceiveBufferChunkSize>"
         "</Sizing>";
  xml += "<Internal><HeartbeatInterval>";
  xml += std::to_string(config.heartbeat_interval_ms);
  xml += "ms</HeartbeatInterval></Internal>";
  return xml;
}

}  // namespace swarmproof::dds
