#include "sim/motion_noise.hpp"

#include <cmath>

namespace texgrid::sim {

formats::Pose2 noisy_step(double d, double c, double t, const MotionNoise& n, std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  auto sigma = [&](double per_d, double per_t) { return std::sqrt(d * d * per_d * per_d + t * t * per_t * per_t); };
  const double along = d + sigma(n.sigma_dd, n.sigma_dt) * unit(rng);
  const double across = c + sigma(n.sigma_cd, n.sigma_ct) * unit(rng);
  const double turn = t + sigma(n.sigma_td, n.sigma_tt) * unit(rng);
  const double ch = std::cos(0.5 * turn), sh = std::sin(0.5 * turn);
  return {ch * along - sh * across, sh * along + ch * across, turn};
}

std::vector<formats::Pose2> simulate_odometry(const std::vector<formats::Pose2>& truth, const MotionNoise& noise,
                                              std::mt19937_64& rng) {
  std::vector<formats::Pose2> odometry;
  if (truth.empty()) return odometry;
  odometry.push_back(truth.front());
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const formats::Pose2 step = formats::between(truth[i], truth[i - 1]);
    const double turn = step.yaw;
    const double ch = std::cos(0.5 * turn), sh = std::sin(0.5 * turn);
    const double distance = ch * step.x + sh * step.y, lateral = -sh * step.x + ch * step.y;
    odometry.push_back(formats::compose(odometry.back(), noisy_step(distance, lateral, turn, noise, rng)));
  }
  return odometry;
}

}  // namespace texgrid::sim
