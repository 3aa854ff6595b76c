#pragma once
// Floor-boundary monocular "laser" (Zhang & Kodagoda, "A Monocular Vision Based Localizer"): one
// color image -> floor-boundary pixels -> a range-bearing scan in the robot frame with per-beam
// covariance. Each step is a free function so it can be tested and tuned on its own;
// `extract_floorline` runs them in the paper's order and keeps every intermediate image.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "formats/camera_config.hpp"

namespace texgrid::localize {

struct FloorlineConfig {
  bool full_range_hue = true;     ///< hue scaled to 0..255 like saturation (else OpenCV's 0..179)
  double canny_blur_sigma_px = 1.4; ///< Gaussian smoothing before Canny (Canny's own first step, as
                                    ///< MATLAB's edge(); OpenCV's Canny has none); 0: none [px]
  double canny_low = 20.0;        ///< Canny hysteresis low threshold [gradient units]
  double canny_high = 60.0;       ///< Canny hysteresis high threshold [gradient units]
  int canny_aperture = 3;         ///< Sobel aperture of Canny (3, 5 or 7)
  int min_component_px = 10;      ///< edge groups smaller than this are removed [px] (paper: 10)
  int dilate_radius_px = 2;       ///< disk structuring element radius [px] (paper: 2)
  int num_rays = 91;              ///< rays cast from the bottom middle, equally spaced in angle
  double ray_fan_deg = 180.0;     ///< angular span of the fan, centred on straight up [deg]
  bool refine_to_edge = true;     ///< step through the dilated blob to the first un-dilated edge pixel
  double sigma_row_px = 1.0;      ///< row uncertainty of a boundary pixel [px] (paper: 1)
  double sigma_col_px = 1.0;      ///< column uncertainty of a boundary pixel [px] (paper: 1)
  double min_range_m = 0.05;      ///< readings closer than this are dropped [m]
  double max_range_m = 8.0;       ///< readings farther than this are dropped (near the horizon) [m]
};

/// One reading of the pseudo-laser.
struct FloorlineReading {
  double range_m = 0.0;
  double bearing_rad = 0.0;          ///< robot frame, counter-clockwise from +x
  double sigma_range_m = 0.0;        ///< sqrt of covariance(0, 0)
  double sigma_bearing_rad = 0.0;    ///< sqrt of covariance(1, 1)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< eq. (7), [m^2, m rad; m rad, rad^2]
  cv::Point pixel;                   ///< boundary pixel (col, row)
};

/// One ray on the image plane: where it started and, when it met a boundary pixel, where.
struct ImageRay {
  double angle_rad = 0.0;            ///< 0 = straight up the image, positive towards the right
  cv::Point end;                     ///< boundary pixel, or the last pixel inside the image
  std::optional<cv::Point> hit;      ///< the boundary pixel, when the ray met one
};

/// Every intermediate image, 8-bit single channel, image size.
struct FloorlineImages {
  cv::Mat hue, saturation, value;    ///< step 1: HSV channels
  cv::Mat subtracted;                ///< step 1: hue - saturation, saturating at 0 (Fig. 3)
  cv::Mat edges;                     ///< step 2: Canny (Fig. 4)
  cv::Mat opened;                    ///< step 3: small groups removed (Fig. 5)
  cv::Mat dilated;                   ///< step 3: dilated with a disk (Fig. 6)
};

struct FloorlineResult {
  FloorlineImages images;
  cv::Point ray_origin;              ///< bottom middle of the image
  std::vector<ImageRay> rays;        ///< step 4, in fan order (left to right)
  std::vector<FloorlineReading> scan;  ///< step 5, in fan order; rays without a reading are absent
  int rays_hit = 0;                  ///< rays that met a boundary pixel
  int beyond_horizon = 0;            ///< hits whose pixel does not meet the floor (or out of range)
};

// --- the steps, in order ---
/// Step 1: BGR (OpenCV's imread order) 8-bit -> H, S, V and H - S (saturating).
void split_hsv(const cv::Mat& bgr, bool full_range_hue, FloorlineImages& out);
/// Step 2: Canny edges on the subtracted image (after Gaussian smoothing, when configured).
cv::Mat detect_edges(const cv::Mat& subtracted, const FloorlineConfig& config);
/// Step 3a: removes 8-connected groups of nonzero pixels with fewer than `min_size` pixels.
cv::Mat remove_small_components(const cv::Mat& binary, int min_size);
/// Step 3b: dilation with a disk of the given radius (radius 0: a copy).
cv::Mat dilate_disk(const cv::Mat& binary, int radius_px);
/// Step 4: rays from `origin` over the fan until each meets a nonzero pixel of `boundary`. With
/// `refine` (an un-dilated image), the hit moves on along the ray to its first nonzero pixel
/// while still inside `boundary`'s blob (or, if it leaves the blob first, to the nonzero pixel
/// of `refine` nearest the hit, up to 4 px away).
std::vector<ImageRay> cast_rays(const cv::Mat& boundary, const cv::Mat* refine, cv::Point origin,
                                int num_rays, double fan_deg);
/// Step 5: the hits back-projected to the floor; out-of-range and above-horizon hits dropped.
std::vector<FloorlineReading> rays_to_scan(const std::vector<ImageRay>& rays, const formats::CameraConfig& camera,
                                           const FloorlineConfig& config, int* beyond_horizon = nullptr);

/// Steps 1-5. `bgr` must be 8-bit, 3 channels (throws std::invalid_argument otherwise, a
/// programmer error: the CLI checks what it reads). When the image size differs from the camera's,
/// the camera is resized with its field of view kept.
FloorlineResult extract_floorline(const cv::Mat& bgr, const formats::CameraConfig& camera,
                                  const FloorlineConfig& config = {});

}  // namespace texgrid::localize
