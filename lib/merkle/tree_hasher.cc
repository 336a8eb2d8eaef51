#include "merkle/tree_hasher.h"

namespace swarmproof {

std::string_view TreeSchemeName(TreeScheme scheme) {
  switch (scheme) {
    case TreeScheme::kRfc9162: return "rfc9162";
    case TreeScheme::kPaper: return "paper";
  }
  return "unknown";
}

std::optional<TreeScheme> ParseTreeScheme(std::string_view name) {
  if (name == "rfc9162") return TreeScheme::kRfc9162;
  if (name == "paper") return TreeScheme::kPaper;
  return std::nullopt;
}

std::optional<TreeScheme> TreeSchemeFromByte(uint8_t value) {
  switch (value) {
    case 1: return TreeScheme::kRfc9162;
    case 2: return TreeScheme::kPaper;
    default: return std::nullopt;
  }
}

}  // namespace swarmproof
