#pragma once
// How many particles the filter holds, owned here alone: the initial set and the bounds that
// KLD-sampling (Fox 2003) adapts the count within at each resampling.
#include <algorithm>
#include <cstddef>
#include <optional>

namespace texgrid::localize {

/// The filter starts with initial_count() particles; with KLD-sampling each resampling keeps
/// between min_count() and max_count(), without it initial_count(). Left unset, the initial count
/// is 2000 and the maximum 5000, or the initial count when that was set (a count asked for alone
/// is also the largest set). The bounds always hold the initial count.
struct ParticleCount {
  static constexpr std::size_t kDefaultInitial = 2000;
  static constexpr std::size_t kDefaultMax = 5000;
  std::optional<std::size_t> initial;  ///< unset: kDefaultInitial
  /// KLD-sampling's fewest. 500, not ROS amcl's 100: on the CARMEN buildings a 100-particle set
  /// weighed by one scan kept an effective sample size of 1-10, too few to hold the true pose
  /// through a wheel slip or a poorly fitting scan (docs/experiments.md).
  std::size_t min = 500;
  std::optional<std::size_t> max;      ///< KLD-sampling's most; unset: `initial` if set, else kDefaultMax

  std::size_t initial_count() const { return initial.value_or(kDefaultInitial); }
  std::size_t min_count() const { return std::min(min, initial_count()); }
  std::size_t max_count() const { return std::max(max.value_or(initial.value_or(kDefaultMax)), initial_count()); }
};

}  // namespace texgrid::localize
