// Mission tokens: unguessable codes shown at a mission's tasks (a random
// code printed or projected next to the colour), so that a task's sensor
// reading is "COLOUR#TOKEN" rather than one of a handful of colours.
//
// Why: a robot's tree holds only hashes, but a hash hides its input only when
// the input cannot be guessed. With eight colours, anyone holding a robot's
// tree recovers the mission by hashing all eight (see audit/). A 128-bit
// token makes each reading one of 2^128 per colour, out of reach of any
// exhaustive search.
//
// A token is 16 bytes written as 22 characters of unpadded base64url (RFC
// 4648 section 5: A-Z a-z 0-9 - _). Only the canonical spelling is a token:
// the last character carries 2 data bits, so it is one of A, Q, g, w. The
// characters avoid every separator the tools use (',', ';', '@', '#'), and
// the longest paper reading, "magenta#" + 22, fits the wire's 32-byte colour.
// Tokens are made from random bytes by the operator's tool (tools/, OpenSSL's
// RAND_bytes); this file only spells them.
#ifndef SWARMPROOF_MISSION_MISSION_TOKEN_H_
#define SWARMPROOF_MISSION_MISSION_TOKEN_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace swarmproof {

inline constexpr size_t kMissionTokenBytes = 16;
inline constexpr int kMissionTokenBits = 8 * static_cast<int>(kMissionTokenBytes);
inline constexpr size_t kMissionTokenChars = 22;
// Between the colour and the token in a reading.
inline constexpr char kTokenSeparator = '#';

using MissionTokenBytes = std::array<uint8_t, kMissionTokenBytes>;

// The 22-character spelling of 16 token bytes.
std::string EncodeMissionToken(const MissionTokenBytes& bytes);
// The same written to out[0, kMissionTokenChars), allocating nothing: for
// searches that spell tokens by the million.
void EncodeMissionToken(const MissionTokenBytes& bytes, char* out);
// The bytes of a canonical token; nullopt for anything else (wrong length,
// a character outside base64url, a non-canonical last character).
std::optional<MissionTokenBytes> DecodeMissionToken(std::string_view text);

// What a robot reads at a task showing `colour` and `token`: "COLOUR#TOKEN".
std::string TokenReading(std::string_view colour, std::string_view token);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_MISSION_TOKEN_H_
