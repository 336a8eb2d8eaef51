#include "sim-bridge/tracker_link.h"

#include <spdlog/spdlog.h>

#include <string>
#include <string_view>

namespace swarmproof::bridge {
namespace {

// The largest UDP payload; a datagram cannot be longer.
constexpr size_t kMaxDatagramBytes = 65507;
// Datagrams read per tick at most, so a flood cannot starve the tick loop.
constexpr size_t kMaxDatagramsPerTick = 100000;

// A garbage line, made fit for a log line: printable ASCII, at most 80 chars.
std::string Printable(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, 80)) out.push_back(c >= 0x20 && c < 0x7f ? c : '?');
  if (s.size() > 80) out += "...";
  return out;
}

}  // namespace

TrackerLink::TrackerLink(UdpSocket listen, UdpSocket send, HostPort listen_at, HostPort command_to,
                         WorldDriver* driver)
    : listen_(std::move(listen)),
      send_(std::move(send)),
      listen_at_(std::move(listen_at)),
      command_to_(std::move(command_to)),
      driver_(driver),
      poses_(driver->robots()) {}

Result<TrackerLink> TrackerLink::Open(const HostPort& listen, const HostPort& command_to, uint32_t domain,
                                      WorldDriver* driver) {
  // DDS domain d uses UDP ports 7400 + 250 d .. + 249 (the first is its
  // multicast discovery port): a tracker there would receive RTPS traffic,
  // or fail to bind.
  const uint32_t dds_low = 7400 + 250 * domain;
  for (const HostPort* hp : {&listen, &command_to}) {
    if (hp->port >= dds_low && hp->port < dds_low + 250) {
      spdlog::warn("UDP {} is in DDS domain {}'s port range {}..{}: pick another tracker port if DDS misbehaves",
                   hp->ToString(), domain, dds_low, dds_low + 249);
    }
  }
  auto bound = UdpSocket::Bind(listen);
  if (!bound.ok()) return Error{"--tracker-listen: " + bound.error()};
  auto send = UdpSocket::SendingTo(command_to);
  if (!send.ok()) return Error{"--command-to: " + send.error()};
  for (size_t i = 0; i < driver->robots(); ++i) driver->SetVisible(i, false);
  return TrackerLink(std::move(bound).value(), std::move(send).value(), listen, command_to, driver);
}

void TrackerLink::LogStart() const {
  auto local = listen_.LocalAddress();
  spdlog::info("tracker: poses from udp {}, commands to udp {}", local.ok() ? local->ToString() : listen_at_.ToString(),
               command_to_.ToString());
}

void TrackerLink::Drain(uint64_t now_ms) {
  const world::World& w = driver_->world();
  const TrackerBounds bounds{poses_.size(), w.arena().side_m(), w.config().robot_radius_m()};
  for (size_t n = 0; n < kMaxDatagramsPerTick; ++n) {
    bool truncated = false;
    auto got = listen_.Receive(kMaxDatagramBytes, &truncated);
    if (!got.ok()) {
      if (bad_log_.Allow(now_ms)) spdlog::warn("tracker socket: {}", got.error());
      break;
    }
    if (!*got) break;
    ++counters_.datagrams;
    if (truncated) {
      ++counters_.lines_bad;
      if (bad_log_.Allow(now_ms)) spdlog::warn("tracker: datagram above {} bytes refused", kMaxDatagramBytes);
      continue;
    }
    for (std::string_view line : SplitLines(**got)) {
      Result<TrackerPose> pose = ParseTrackerLine(line, bounds);
      if (!pose.ok()) {
        ++counters_.lines_bad;
        uint64_t suppressed = 0;
        if (bad_log_.Allow(now_ms, &suppressed)) {
          spdlog::warn("tracker line refused ({}): {}{}", pose.error(), Printable(line),
                       suppressed > 0 ? " (and " + std::to_string(suppressed) + " more before)" : "");
        }
        continue;
      }
      ++counters_.lines_ok;
      if (!pose->versioned && !unversioned_logged_) {
        unversioned_logged_ = true;
        spdlog::info("tracker: pose lines without \"version\", read as version {} (docs/tracker-protocol.md)",
                     kTrackerProtocolVersion);
      }
      std::optional<TrackerPose>& held = poses_[pose->robot - 1];
      if (held && pose->t_ms < held->t_ms) {
        ++counters_.lines_stale;  // reordered on the way: keep the newer
        continue;
      }
      if (!held) {
        spdlog::info("robot {}: first pose from the tracker ({:.3f}, {:.3f}, {:.3f} rad)", pose->robot, pose->x,
                     pose->y, pose->theta);
        driver_->SetVisible(pose->robot - 1, true);
      }
      held = *pose;
    }
  }
  for (size_t i = 0; i < poses_.size(); ++i) {
    if (!poses_[i]) continue;
    if (Status s = driver_->SetPose(i, {poses_[i]->x, poses_[i]->y, poses_[i]->theta}); !s.ok()) {
      // Cannot happen: ParseTrackerLine checks what SetPose checks.
      spdlog::error("robot {}: tracker pose refused by the world: {}", i + 1, s.error());
    }
  }
}

void TrackerLink::Forward(const dds::MotionCommand& c, uint64_t now_ms) {
  if (Status s = send_.Send(FormatCommandLine(c)); !s.ok()) {
    ++counters_.forward_errors;
    if (forward_log_.Allow(now_ms)) spdlog::warn("forwarding robot {}'s command: {}", c.robot, s.error());
    return;
  }
  ++counters_.commands_forwarded;
}

}  // namespace swarmproof::bridge
