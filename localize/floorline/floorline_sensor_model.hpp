#pragma once
// The floorline pseudo-laser as a particle-filter sensor model: a likelihood
// field on the 2D floor map whose per-beam sigma comes from each reading's range-bearing
// covariance (the paper's eq. 7), so far readings, which are less certain, weigh less.
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "formats/grid2d.hpp"
#include "localize/core/sensor_model.hpp"
#include "localize/floorline/floorline.hpp"

namespace texgrid::localize {

struct FloorlineModelConfig {
  FloorlineConfig extraction;       ///< image -> scan
  std::optional<formats::CameraConfig> camera;  ///< default: the log's camera.yaml, else built-in defaults
  double max_image_dt_s = 0.25;     ///< [s] an observation without an image uses the log's nearest frame within this
  std::size_t beams = 60;           ///< readings used per image, evenly spread; 0: all
  double sigma_floor_m = 0.05;      ///< [m] added in quadrature to every beam's sigma (map cells)
  double sigma_max_m = 1.0;         ///< [m] beams whose sigma exceeds this are not used
  double z_hit = 0.9;               ///< weight of the Gaussian around the nearest wall
  double z_rand = 0.1;              ///< weight of a uniform reading over [0, extraction.max_range_m]
  double max_distance_m = 2.0;      ///< [m] distances to the nearest wall are clamped here
  /// Multiplies the summed log-likelihood: the beams are not independent. Readings along one
  /// boundary share its error (about 5 of ~57 beams an image are independent: 0.09 a beam), and
  /// on a map built from scans a stretch of boundary the map does not hold can pull the cloud off:
  /// 0.1 lost the demo lab's whole loop in 4 of 9 runs, 0.04 in none, at 12-100 particles too
  /// (docs/experiments.md, "The floor boundary's default scale").
  double likelihood_scale = 0.04;
};

/// Reads the image of a camera frame (path relative to the log's folder). Returns an empty Mat
/// when it cannot; the model then skips the step.
using ImageSource = std::function<cv::Mat(const formats::CameraFrame&, const formats::RobotLog*)>;
ImageSource image_file_source();

/// The model keeps a pointer to the grid: it must outlive the model.
class FloorlineSensorModel final : public SensorModel {
 public:
  explicit FloorlineSensorModel(const formats::Grid2D& grid, FloorlineModelConfig config = {},
                                ImageSource images = image_file_source());

  void log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                      std::span<double> out) const override;
  bool accepts(const Observation& z) const override;
  double terms(const Observation& z) const override;

  /// The camera frame of z: z.camera, else the frame of z.log nearest to z.t within max_image_dt_s.
  const formats::CameraFrame* frame_for(const Observation& z) const;
  /// The scan of one observation's image (extracted once per observation, cached: concurrent
  /// calls for the same frame share one extraction under a lock).
  std::vector<FloorlineReading> scan_for(const Observation& z) const;
  /// Sum over readings of log(z_hit N(d; 0, sigma_k) + z_rand / max_range), d the distance of the
  /// reading's end point (pose ⊕ reading) to the nearest occupied cell; before likelihood_scale.
  double score(const std::vector<FloorlineReading>& scan, const formats::Pose2& pose) const;
  /// The readings used: evenly subsampled to config.beams, sigma_max_m applied.
  std::vector<FloorlineReading> select(const std::vector<FloorlineReading>& scan) const;
  /// sigma_k of one reading: sqrt(sigma_floor^2 + sigma_range^2 + (range * sigma_bearing)^2) [m].
  double beam_sigma(const FloorlineReading& r) const;

 private:
  const formats::Grid2D* grid_;
  FloorlineModelConfig config_;
  ImageSource images_;
  std::vector<float> distance_;  ///< per cell, to the nearest occupied cell [m]
  struct Cached {
    const formats::CameraFrame* frame = nullptr;
    double t = 0.0;
    std::vector<FloorlineReading> scan;
  };
  mutable std::mutex cache_mutex_;
  mutable std::optional<Cached> cache_;
};

}  // namespace texgrid::localize
