#pragma once
// The seed paper's monocular sensor model (section V-B) as pure functions on images: per-channel
// normalization, the L2 distance of normalized images, inpainting of what the map cannot render,
// and the missing-texture decision (delayed resampling) over a whole particle set.
#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <span>

#include "localize/core/sensor_model.hpp"
#include "render/voxel_render.hpp"

namespace texgrid::localize {

/// What the score does with the pixels a render has no color for (missing occupancy or texture).
enum class GapScoring {
  kInpaint,  ///< the paper: Navier–Stokes inpainting, then every pixel compared
  kMask,     ///< compared over the textured pixels only, both images normalized there, l^2 scaled to all pixels
};
/// "inpaint" | "mask": the spelling of the command line (--camera-gaps) and of summary.json.
const char* gap_scoring_name(GapScoring gaps);

/// How the likelihood's temperature sigma^2 of p ∝ exp(-l^2 / 2 sigma^2) is set.
enum class Temperature {
  /// From the data of the run: each update finds the sigma^2 at which the weights' effective sample
  /// size (sum w)^2 / sum w^2 is target_ess_fraction of the scored particles (the survival-rate
  /// rule of the annealed particle filter, Deutscher, Blake, Reid, CVPR 2000, sec. 4: alpha = 0.5),
  /// and weighs with the median of those over the run's updates so far. The scene's contrast sets
  /// the scale; within the run one scale, so an update whose views differ more than usual weighs
  /// more sharply (a per-update rule would make every update equally sharp: the set's own spread
  /// normalized away, noise among near-equal views selected as strongly as real differences).
  kRunEffectiveSampleSize,
  kEffectiveSampleSize,  ///< the per-update sigma^2 above, without the run's median
  kConstant,             ///< CameraScoreConfig::sigma2 at every update
};
/// "run-ess" | "ess" | "constant": the spelling of summary.json.
const char* temperature_name(Temperature t);

/// The four parameters of section V-B plus the scoring image size.
struct CameraScoreConfig {
  int width = 64, height = 48;          ///< [px] scoring resolution (render and downsampled camera image)
  /// sigma^2 of p ∝ exp(-l^2 / 2 sigma^2). The paper only says "empirically chosen"; l^2 sums
  /// width·height·3 normalized values (0 for identical images, about 2 per value for unrelated ones).
  /// sd(l^2) / 2 over a tracking cloud gives the cloud a log-weight spread of 1 (a pose one sd
  /// worse weighs 1/e): informative without collapsing the set onto one particle (the figures in
  /// docs/experiments.md, "Camera score: temperature and gaps").
  double sigma2 = 800.0;
  Temperature temperature = Temperature::kRunEffectiveSampleSize;  ///< sigma2 above: kConstant (and fallback)
  double target_ess_fraction = 0.5;     ///< kEffectiveSampleSize: N_eff / N the weights are given
  /// kRunEffectiveSampleSize: the median over this many latest updates (0: every update of the run).
  /// A global start's first updates weigh a set spread over the whole map, whose sigma^2 is several
  /// times a gathered set's; over the whole run they keep the weights nearly flat long after the set
  /// has gathered (docs/experiments.md, "Kidnapped robot: what holds the set off the truth, per seed").
  std::size_t temperature_window = 0;
  double missing_texture_t1 = 0.025;    ///< t1: fraction of a render's pixels missing texture
  double delayed_t2 = 0.5;              ///< t2: fraction of the particles over t1 that delays resampling
  double max_missing_occupancy = 0.5;   ///< more than this fraction missing occupancy: probability zero
  double inpaint_radius_px = 3.0;       ///< [px] OpenCV Navier–Stokes inpainting radius
  /// The paper inpaints. An inpainted gap (a window, an unmapped ceiling or doorway) is colored
  /// from its surroundings, unlike what the camera sees there, and it moves with the pose, so
  /// nearby poses differ by where their gaps fall rather than by their views; masking compares the
  /// views only (docs/experiments.md, "Camera score: temperature and gaps").
  GapScoring gaps = GapScoring::kInpaint;
};

/// One particle's render compared with the camera image.
struct ParticleScore {
  double missing_texture = 0.0;    ///< fraction of pixels
  double missing_occupancy = 0.0;  ///< fraction of pixels
  bool zero_weight = false;        ///< missing_occupancy > max_missing_occupancy
  double l2_squared = 0.0;         ///< ||normalized render - normalized camera||^2 (not when zero_weight)
  bool scored = false;
};

/// Each channel of a CV_8UC3 image to mean 0, std 1 (a constant channel becomes 0): CV_32FC3.
cv::Mat normalize_channels(const cv::Mat& bgr);
/// Sum over pixels and channels of (a - b)^2 of two CV_32FC3 images of one size.
double squared_l2(const cv::Mat& a, const cv::Mat& b);
/// ||normalize(a) - normalize(b)||^2 over the nonzero pixels of `mask` only, each image normalized
/// per channel over those pixels, times pixels / masked pixels (comparable with squared_l2 of
/// whole images). `a` CV_8UC3 or CV_32FC3, `b` CV_32FC3 (normalization is affine-invariant, so a
/// normalized camera image serves), `mask` CV_8UC1, all of one size. Fewer than two masked pixels:
/// the l^2 of unrelated images (2 per value).
double masked_squared_l2(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);
/// The camera image at scoring size (cv::INTER_AREA), normalized.
cv::Mat scoring_image(const cv::Mat& camera_bgr, const CameraScoreConfig& config);
/// OpenCV's Navier–Stokes inpainting of the nonzero pixels of `mask` in a CV_8UC3 image, also
/// where a hole touches the image border (OpenCV alone fills those from the hole's own values).
cv::Mat inpaint_navier_stokes(const cv::Mat& bgr, const cv::Mat& mask, double radius_px);
/// The render's color with every non-textured pixel filled by Navier–Stokes inpainting.
cv::Mat inpainted(const render::VoxelView& view, const CameraScoreConfig& config);

/// Pixel fractions of a render, before any inpainting or scoring.
ParticleScore classify(const render::VoxelView& view, const CameraScoreConfig& config);
/// Fills in l2_squared (inpaints, normalizes, compares; or masks, config.gaps) unless the particle
/// has zero weight.
void score(ParticleScore& s, const render::VoxelView& view, const cv::Mat& camera_normalized,
           const CameraScoreConfig& config);
/// log p = -l^2 / (2 sigma^2), -inf for zero weight.
double log_weight(const ParticleScore& s, double sigma2);
/// log_weight with config.sigma2.
double log_weight(const ParticleScore& s, const CameraScoreConfig& config);

/// The sigma^2 at which the weights exp(-l2_i / 2 sigma^2) have an effective sample size
/// (sum w)^2 / sum w^2 of target_fraction · l2.size() (clamped to [1, size]): found by bisection on
/// 1 / sigma^2, the effective sample size falling monotonically in it. nullopt when the l2 are all
/// equal (any sigma^2 gives equal weights) or fewer than two.
std::optional<double> sigma2_for_effective_sample_size(std::span<const double> l2, double target_fraction);
/// The sigma^2 of one update's set: config.sigma2 (kConstant), else sigma2_for_effective_sample_size
/// over the scored particles (config.sigma2 when that is undefined). kRunEffectiveSampleSize takes
/// the run's median of these (CameraSensorModel).
double update_sigma2(std::span<const ParticleScore> scores, const CameraScoreConfig& config);

/// Delayed resampling: true when more than t2·N particles miss texture on more than t1 of their pixels.
bool delays_resampling(std::span<const ParticleScore> scores, const CameraScoreConfig& config);

}  // namespace texgrid::localize
