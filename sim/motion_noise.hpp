#pragma once
// Odometry corrupted the way the Eliazar-Parr motion model assumes (design.md, algorithm notes):
// three independent Gaussian terms along the motion, across it and in the turn, each with a
// standard deviation linear in the step's translation D and rotation T.
#include <random>
#include <vector>

#include "formats/pose.hpp"

namespace texgrid::sim {

struct MotionNoise {
  double sigma_dd = 0.06;   ///< along-track std per metre travelled [m/m]
  double sigma_dt = 0.005;  ///< along-track std per radian turned [m/rad]
  double sigma_cd = 0.03;   ///< cross-track std per metre [m/m]
  double sigma_ct = 0.005;  ///< cross-track std per radian [m/rad]
  double sigma_td = 0.04;   ///< turn std per metre [rad/m]
  double sigma_tt = 0.06;   ///< turn std per radian [rad/rad]
};

/// The odometry's report of one true step (D along and C across the heading halfway through the
/// step, T turn): D' ~ N(D, D^2 s_dd^2 + T^2 s_dt^2), C' ~ N(C, D^2 s_cd^2 + T^2 s_ct^2),
/// T' ~ N(T, D^2 s_td^2 + T^2 s_tt^2), applied as rotate T'/2, move (D', C'), rotate T'/2 (the
/// decomposition of the localizer's Eliazar-Parr model). Returned as an increment in the robot frame.
formats::Pose2 noisy_step(double distance_m, double lateral_m, double turn_rad, const MotionNoise& noise,
                          std::mt19937_64& rng);

/// Odometry poses for a true path, starting at truth[0]: each step's increment decomposed into D, C
/// and T as above and corrupted by noisy_step (without noise the odometry is the true path).
std::vector<formats::Pose2> simulate_odometry(const std::vector<formats::Pose2>& truth, const MotionNoise& noise,
                                              std::mt19937_64& rng);

}  // namespace texgrid::sim
