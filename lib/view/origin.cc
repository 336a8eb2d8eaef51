#include "view/origin.h"

#include <algorithm>
#include <cctype>

namespace swarmproof::view {

namespace {

bool SameText(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

bool IsLoopback(std::string_view a) { return a == "::1" || a.substr(0, 4) == "127."; }

}  // namespace

OriginPolicy PolicyFor(std::string_view address, unsigned port) {
  OriginPolicy p;
  if (address == "0.0.0.0" || address == "::" || address.empty()) return p;
  const std::string suffix = ":" + std::to_string(port);
  const bool v6 = address.find(':') != std::string_view::npos;
  p.hosts.push_back((v6 ? "[" + std::string(address) + "]" : std::string(address)) + suffix);
  if (IsLoopback(address)) p.hosts.push_back("localhost" + suffix);
  return p;
}

OriginVerdict CheckRequest(const OriginPolicy& policy, std::string_view host, std::optional<std::string_view> origin) {
  if (host.empty()) return OriginVerdict::kBadHost;
  if (!policy.hosts.empty() &&
      std::none_of(policy.hosts.begin(), policy.hosts.end(), [&](const std::string& h) { return SameText(h, host); })) {
    return OriginVerdict::kBadHost;
  }
  if (!origin) return OriginVerdict::kAllowed;
  const std::string own = "http://" + std::string(host);
  return SameText(*origin, own) ? OriginVerdict::kAllowed : OriginVerdict::kForeignOrigin;
}

}  // namespace swarmproof::view
