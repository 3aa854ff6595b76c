#pragma once
// Low-variance (systematic) resampling (Thrun, Burgard, Fox, table 4.4): one random offset,
// m evenly spaced pointers into the cumulative weights. O(n + m), and a particle of weight w is
// drawn floor(m w) or ceil(m w) times.
#include <cstdint>
#include <random>
#include <vector>

namespace texgrid::localize {

/// Indices of m draws from normalized `weights` (sum 1), in increasing order.
std::vector<std::uint32_t> low_variance_resample(const std::vector<double>& weights, std::size_t m,
                                                 std::mt19937_64& rng);

}  // namespace texgrid::localize
