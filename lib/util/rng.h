// Rng: the world's source of randomness, a seedable xoshiro256** generator
// (Blackman and Vigna, 2018) seeded through SplitMix64, with the few
// distributions the world needs implemented here by hand.
//
// Why not <random>: std::mt19937_64 itself is fully specified, but
// std::uniform_real_distribution and friends are implementation-defined, so
// the same seed could place robots differently under libstdc++ and libc++.
// Everything here is integer arithmetic plus one exact conversion, so a seed
// gives the same stream on every conforming platform.
//
// Invariants: the state is never all zero (SplitMix64 cannot produce four zero
// words in a row from any seed), so the stream never degenerates.
//
// Thread-safety: none; a value type, copy it to fork a stream.
#ifndef SWARMPROOF_UTIL_RNG_H_
#define SWARMPROOF_UTIL_RNG_H_

#include <array>
#include <cstdint>

namespace swarmproof::world {

// SplitMix64 step: advances `state` and returns the next output. Used to
// expand one 64-bit seed into xoshiro's 256-bit state.
inline uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t sm = seed;
    for (auto& word : s_) word = SplitMix64(sm);
  }

  // The next raw 64-bit output (xoshiro256**).
  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1): the top 53 bits scaled by 2^-53, an exact conversion,
  // so every representable multiple of 2^-53 is equally likely.
  double UniformDouble() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  // Uniform in [lo, hi] (hi itself only through rounding, with probability
  // about 2^-53). REQUIRES: lo <= hi, both finite.
  double UniformReal(double lo, double hi) { return lo + (hi - lo) * UniformDouble(); }

  // Uniform in [0, n), without modulo bias: outputs below 2^64 mod n are
  // rejected so the accepted range is a whole number of copies of [0, n).
  // REQUIRES: n >= 1
  uint64_t UniformInt(uint64_t n) {
    const uint64_t threshold = (0 - n) % n;  // == 2^64 mod n
    for (;;) {
      const uint64_t r = Next();
      if (r >= threshold) return r % n;
    }
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::array<uint64_t, 4> s_{};
};

}  // namespace swarmproof::world

#endif  // SWARMPROOF_UTIL_RNG_H_
