#pragma once
// Laser sensor models on the 2D floor map (formats::Grid2D), behind SensorModel.
//  - LikelihoodFieldModel: a beam end point's likelihood depends on its distance to the nearest
//    occupied cell; log p per cell is precomputed, so a beam costs one lookup.
//  - BeamModel: the expected range is ray cast in the grid; hit + short + max + random mixture.
//  - PropagationModel: Eliazar & Parr's ray propagation (design.md): the beam stops in cell j
//    with probability P_stop,j * prod_{i<j} (1 - P_stop,i); the reading is Gaussian around d_j.
// The models keep a pointer to the grid: it must outlive them.
#include <vector>

#include "formats/grid2d.hpp"
#include "localize/core/sensor_model.hpp"
#include "localize/laser/laser_beams.hpp"

namespace texgrid::localize {

/// Shared skeleton: subsample the beams once per batch, then score each pose.
class LaserModel : public SensorModel {
 public:
  explicit LaserModel(LaserModelConfig config) : config_(config) {}
  void log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                      std::span<double> out) const final;
  bool accepts(const Observation& z) const final { return z.laser != nullptr && !z.laser->ranges.empty(); }
  double terms(const Observation& z) const final;
  /// A beam costs a few nanoseconds: the first update weighs 40 uniform draws per particle.
  std::size_t global_candidates() const override { return 40; }
  const LaserModelConfig& config() const { return config_; }

 protected:
  /// Sum over beams of log p(range | pose), before likelihood_scale.
  virtual double score(const BeamSet& beams, const formats::Pose2& pose) const = 0;
  LaserModelConfig config_;
};

/// The table's random term uses config.max_range, or 30 m when that is 0 (it only sets the floor
/// of the per-beam likelihood).
class LikelihoodFieldModel final : public LaserModel {
 public:
  LikelihoodFieldModel(const formats::Grid2D& grid, LaserModelConfig config = {});
  /// One lookup per beam: the global start can afford to scan-match every draw (GlobalStartConfig).
  bool refines_global_start() const override { return true; }

 protected:
  double score(const BeamSet& beams, const formats::Pose2& pose) const override;

 private:
  const formats::Grid2D* grid_;
  std::vector<float> log_p_;  ///< per cell: log(z_hit N(d; 0, sigma) + z_rand / range); last: off the map
  float log_p_outside_ = 0.f; ///< an end point off the map: as far from any wall as the table goes
  double log_z_max_ = 0.0;    ///< a no-return beam
};

/// Ray casting through the grid, accelerated by the distance field (steps as long as the
/// distance to the nearest occupied cell allows). Returns the range to the first occupied cell,
/// or max_range.
class RayCaster {
 public:
  explicit RayCaster(const formats::Grid2D& grid);
  double cast(double x, double y, double cos_a, double sin_a, double max_range) const;

 private:
  const formats::Grid2D* grid_;
  std::vector<float> distance_;
};

class BeamModel final : public LaserModel {
 public:
  BeamModel(const formats::Grid2D& grid, LaserModelConfig config = {});

 protected:
  double score(const BeamSet& beams, const formats::Pose2& pose) const override;

 private:
  RayCaster caster_;
};

class PropagationModel final : public LaserModel {
 public:
  PropagationModel(const formats::Grid2D& grid, LaserModelConfig config = {});

 protected:
  double score(const BeamSet& beams, const formats::Pose2& pose) const override;

 private:
  double beam_likelihood(double x, double y, double cos_a, double sin_a, double range, bool no_return,
                         double max_range) const;
  const formats::Grid2D* grid_;
  std::vector<float> log_pass_;  ///< per cell: log(1 - P_stop) per metre travelled inside it
};

}  // namespace texgrid::localize
