#pragma once
// Evenly spread directions for synthetic panoramic scans: the i-th of n points of a Fibonacci sphere.
#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace texgrid::testing {

inline Eigen::Vector3d fibonacci_direction(std::size_t i, std::size_t n) {
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
  const double r = std::sqrt(1.0 - z * z), phi = golden * static_cast<double>(i);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace texgrid::testing
