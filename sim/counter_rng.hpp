#pragma once
// Counter-based random numbers: the value for (seed, stream, index) is a pure function of those
// three, so rays cast in parallel in any order draw the same noise.
#include <cmath>
#include <cstdint>

namespace texgrid::sim {

inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

/// Uniform in (0, 1).
inline double counter_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  const std::uint64_t h = mix64(mix64(mix64(seed) ^ (stream * 0x9E3779B97F4A7C15ull)) ^ index);
  return (static_cast<double>(h >> 11) + 0.5) / static_cast<double>(1ull << 53);
}

/// Standard normal (Box-Muller over two counter draws).
inline double counter_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  const double u1 = counter_uniform(seed, stream, 2 * index);
  const double u2 = counter_uniform(seed, stream, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace texgrid::sim
