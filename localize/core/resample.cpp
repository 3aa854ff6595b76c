#include "localize/core/resample.hpp"

namespace texgrid::localize {

std::vector<std::uint32_t> low_variance_resample(const std::vector<double>& weights, std::size_t m,
                                                 std::mt19937_64& rng) {
  std::vector<std::uint32_t> out;
  if (weights.empty() || m == 0) return out;
  out.reserve(m);
  const double step = 1.0 / double(m);
  const double r = std::uniform_real_distribution<double>(0.0, step)(rng);
  double c = weights[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double u = r + double(k) * step;
    while (u > c && i + 1 < weights.size()) c += weights[++i];
    out.push_back(std::uint32_t(i));
  }
  return out;
}

}  // namespace texgrid::localize
