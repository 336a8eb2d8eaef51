// The view's page (tools/swarmctl/view_page/: HTML, JS, CSS), built into
// swarmctl by tools/swarmctl/embed-assets.cmake: served from memory, so the
// page works offline and loads nothing from anywhere else.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_VIEW_ASSETS_H_
#define SWARMPROOF_TOOLS_SWARMCTL_VIEW_ASSETS_H_

#include <span>
#include <string_view>

namespace swarmproof::swarmctl {

struct ViewAsset {
  std::string_view path;  // "/index.html"
  std::string_view content_type;
  std::string_view bytes;
};

std::span<const ViewAsset> ViewAssets();

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_VIEW_ASSETS_H_
