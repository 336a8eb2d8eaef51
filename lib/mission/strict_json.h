// ParseStrictJson: JSON text to a document, refusing what nlohmann/json would
// quietly accept: a key repeated within one object (it would keep the last,
// so a file could mean something its author did not see). Used by every
// file format of the core that is JSON (missions, world profiles).
#ifndef SWARMPROOF_MISSION_STRICT_JSON_H_
#define SWARMPROOF_MISSION_STRICT_JSON_H_

#include <string_view>

#include <nlohmann/json.hpp>

#include "util/result.h"

namespace swarmproof {

// The document, or a one-line reason (with the byte position for a syntax
// error, the key for a repeated key).
Result<nlohmann::json> ParseStrictJson(std::string_view text);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_STRICT_JSON_H_
