#pragma once
// Synthetic panoramic scans: evenly spread directions (a Fibonacci sphere) cast into a scene.
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>

#include "formats/color_cloud.hpp"

namespace texgrid::testing {

/// The i-th of n directions of a Fibonacci sphere.
inline Eigen::Vector3d fibonacci_direction(std::size_t i, std::size_t n) {
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
  const double r = std::sqrt(1.0 - z * z), phi = golden * static_cast<double>(i);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// A scan from `station` in the sensor frame (T_world_sensor = translation only): `n` directions,
/// range noise N(0, noise_m) along each ray. `cast(origin, dir)` returns the ray's distance to the
/// first surface and that surface's colour.
template <class Cast>
formats::ColorCloud panoramic_scan(const Eigen::Vector3d& station, std::size_t n, double noise_m, std::uint64_t seed,
                                   Cast&& cast) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  formats::ColorCloud cloud;
  cloud.reserve(n);
  cloud.colors.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d dir = fibonacci_direction(i, n);
    const auto [distance, color] = cast(station, dir);
    const Eigen::Vector3d point = dir * (static_cast<double>(distance) + noise(rng));
    cloud.points.push_back(point.cast<float>());
    cloud.colors.push_back(color);
  }
  return cloud;
}

}  // namespace texgrid::testing
