#pragma once
// KLD-sampling (Fox 2003): how many particles keep the KL divergence between the sample-based
// and the true posterior below epsilon with probability 1 - delta, given k occupied histogram bins.
#include <cstddef>
#include <cstdint>
#include <unordered_set>

#include "formats/pose.hpp"

namespace texgrid::localize {

/// The bound's parameters; the count's limits are ParticleCount's (particle_count.hpp).
struct KldConfig {
  bool enabled = true;
  double epsilon = 0.05;             ///< bound on the KL divergence
  double delta = 0.01;               ///< 1 - delta is the confidence (z_{1-delta} = 2.326)
  double bin_xy = 0.5;               ///< [m] histogram bin size in x and y
  double bin_yaw = 10.0 * M_PI / 180.0;  ///< [rad] histogram bin size in yaw
};

/// Standard normal quantile: z with P(Z <= z) = p, p in (0, 1) (Acklam's rational approximation,
/// relative error < 1.2e-9).
double normal_quantile(double p);

/// n = (k-1)/(2 eps) * (1 - 2/(9(k-1)) + sqrt(2/(9(k-1))) z_{1-delta})^3 (Fox 2003, eq. 13);
/// 1 for k <= 1. Not clamped.
double kld_bound(std::size_t k, double epsilon, double delta);

/// The (x, y, yaw) histogram whose occupied bins KLD-sampling counts.
class KldHistogram {
 public:
  explicit KldHistogram(const KldConfig& config) : config_(config) {}
  /// Adds a sample; returns true if it fell into a bin that was empty.
  bool add(const formats::Pose2& pose);
  std::size_t occupied_bins() const { return bins_.size(); }
  void clear() { bins_.clear(); }

 private:
  KldConfig config_;
  std::unordered_set<std::uint64_t> bins_;
};

}  // namespace texgrid::localize
