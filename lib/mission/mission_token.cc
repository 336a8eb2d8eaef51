#include "mission/mission_token.h"

namespace swarmproof {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

int ValueOf(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '-') return 62;
  if (c == '_') return 63;
  return -1;
}

}  // namespace

void EncodeMissionToken(const MissionTokenBytes& bytes, char* out) {
  uint32_t acc = 0;
  int bits = 0;
  for (uint8_t b : bytes) {
    acc = (acc << 8) | b;
    bits += 8;
    while (bits >= 6) {
      bits -= 6;
      *out++ = kAlphabet[(acc >> bits) & 0x3f];
    }
  }
  // 128 = 21 x 6 + 2: the last character holds the final 2 bits, zero-filled.
  if (bits > 0) *out = kAlphabet[(acc << (6 - bits)) & 0x3f];
}

std::string EncodeMissionToken(const MissionTokenBytes& bytes) {
  std::string out(kMissionTokenChars, '\0');
  EncodeMissionToken(bytes, out.data());
  return out;
}

std::optional<MissionTokenBytes> DecodeMissionToken(std::string_view text) {
  if (text.size() != kMissionTokenChars) return std::nullopt;
  MissionTokenBytes out{};
  size_t n = 0;
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const int v = ValueOf(text[i]);
    if (v < 0) return std::nullopt;
    if (i + 1 == text.size()) {
      // 2 data bits and 4 zero bits; anything else spells no 16-byte value.
      if ((v & 0x0f) != 0) return std::nullopt;
      acc = (acc << 2) | static_cast<uint32_t>(v >> 4);
      bits += 2;
    } else {
      acc = (acc << 6) | static_cast<uint32_t>(v);
      bits += 6;
    }
    if (bits >= 8) {
      bits -= 8;
      out[n++] = static_cast<uint8_t>((acc >> bits) & 0xff);
    }
  }
  return out;
}

std::string TokenReading(std::string_view colour, std::string_view token) {
  std::string out(colour);
  out.push_back(kTokenSeparator);
  out.append(token);
  return out;
}

}  // namespace swarmproof
