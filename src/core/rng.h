#pragma once
/// Seeded, reproducible random numbers. PCG32 (O'Neill 2014): small state, fast, and streams that can be
/// split deterministically per task (same seed + same stream id → same numbers on any thread count).
#include <cstdint>

namespace penumbra {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0x853c49e6748fea9bULL, uint64_t stream = 0xda3e39cb94b95bdbULL) {
    m_state = 0;
    m_inc = (stream << 1u) | 1u;
    nextU32();
    m_state += seed;
    nextU32();
  }

  uint32_t nextU32() {
    uint64_t old = m_state;
    m_state = old * 6364136223846793005ULL + m_inc;
    uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
  }

  /// Uniform double in [0, 1).
  double uniform() {
    uint64_t hi = nextU32(), lo = nextU32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1.0p-53;
  }

 private:
  uint64_t m_state;
  uint64_t m_inc;
};

/// Mixes several integers into one seed (splitmix64 finaliser), for per-task streams.
inline uint64_t mixSeed(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  uint64_t z = a + 0x9e3779b97f4a7c15ULL * (1 + b) + 0xbf58476d1ce4e5b9ULL * (1 + c);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace penumbra
