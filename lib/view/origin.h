// Which requests the view's server answers. A page of another site, open in
// the same browser, can make it send requests to 127.0.0.1 (and a name it
// controls can be made to resolve there: DNS rebinding). So the server
// answers only requests whose Host is one of its own names, and, when the
// browser says where a request comes from (Origin), only its own origin.
#ifndef SWARMPROOF_VIEW_ORIGIN_H_
#define SWARMPROOF_VIEW_ORIGIN_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmproof::view {

struct OriginPolicy {
  // Host header values accepted ("127.0.0.1:8080", "localhost:8080"), compared
  // without case. Empty: any host (a server bound to every interface), but an
  // Origin must still name the Host it was sent to.
  std::vector<std::string> hosts;
};

// The policy for a server listening on `address`:`port`: its own address, and
// "localhost" when the address is a loopback one. An unspecified address
// (0.0.0.0, ::) accepts any Host.
OriginPolicy PolicyFor(std::string_view address, unsigned port);

enum class OriginVerdict { kAllowed, kBadHost, kForeignOrigin };

// `origin` is the Origin header, absent when the request has none (a
// browser's own navigation, curl). "null" (a sandboxed or file page) is foreign.
OriginVerdict CheckRequest(const OriginPolicy& policy, std::string_view host, std::optional<std::string_view> origin);

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_ORIGIN_H_
