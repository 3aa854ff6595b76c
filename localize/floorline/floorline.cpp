#include "localize/floorline/floorline.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "localize/floorline/floor_projection.hpp"

namespace texgrid::localize {

void split_hsv(const cv::Mat& bgr, bool full_range_hue, FloorlineImages& out) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, full_range_hue ? cv::COLOR_BGR2HSV_FULL : cv::COLOR_BGR2HSV);
  cv::Mat channels[3];
  cv::split(hsv, channels);
  out.hue = channels[0];
  out.saturation = channels[1];
  out.value = channels[2];
  cv::subtract(out.hue, out.saturation, out.subtracted);  // CV_8U: negative differences become 0
}

cv::Mat detect_edges(const cv::Mat& subtracted, const FloorlineConfig& config) {
  cv::Mat smoothed = subtracted, edges;
  if (config.canny_blur_sigma_px > 0.0) {
    cv::GaussianBlur(subtracted, smoothed, cv::Size(0, 0), config.canny_blur_sigma_px, config.canny_blur_sigma_px,
                     cv::BORDER_REPLICATE);
  }
  cv::Canny(smoothed, edges, config.canny_low, config.canny_high, config.canny_aperture, /*L2gradient=*/true);
  return edges;
}

cv::Mat remove_small_components(const cv::Mat& binary, int min_size) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i) keep[static_cast<std::size_t>(i)] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_size;
  cv::Mat out = cv::Mat::zeros(binary.size(), CV_8U);
  for (int r = 0; r < labels.rows; ++r) {
    const int* label = labels.ptr<int>(r);
    std::uint8_t* dst = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < labels.cols; ++c) dst[c] = keep[static_cast<std::size_t>(label[c])] ? 255 : 0;
  }
  return out;
}

cv::Mat dilate_disk(const cv::Mat& binary, int radius_px) {
  if (radius_px <= 0) return binary.clone();
  const cv::Mat disk = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius_px + 1, 2 * radius_px + 1));
  cv::Mat out;
  cv::dilate(binary, out, disk);
  return out;
}

namespace {

constexpr int kRefineSearchPx = 4;  // covers dilation radii up to 4

// The nonzero pixel of `image` nearest to `p` within a square of half-size `reach`.
std::optional<cv::Point> nearest_nonzero(const cv::Mat& image, cv::Point p, int reach) {
  std::optional<cv::Point> best;
  int best_d2 = reach * reach + 1;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const cv::Point q(p.x + dx, p.y + dy);
      const int d2 = dx * dx + dy * dy;
      if (d2 >= best_d2 || q.x < 0 || q.y < 0 || q.x >= image.cols || q.y >= image.rows) continue;
      if (image.at<std::uint8_t>(q) == 0) continue;
      best = q;
      best_d2 = d2;
    }
  }
  return best;
}

// Walks from `origin` along `angle` (0 = up, positive to the right) one dominant-axis pixel a step.
ImageRay cast_one_ray(const cv::Mat& boundary, const cv::Mat* refine, cv::Point origin, double angle) {
  ImageRay ray;
  ray.angle_rad = angle;
  const double dx = std::sin(angle), dy = -std::cos(angle);
  const double step = 1.0 / std::max(std::abs(dx), std::abs(dy));
  const cv::Rect inside(0, 0, boundary.cols, boundary.rows);
  auto at = [&](int k) {
    return cv::Point(static_cast<int>(std::lround(origin.x + k * step * dx)),
                     static_cast<int>(std::lround(origin.y + k * step * dy)));
  };
  ray.end = origin;
  for (int k = 0;; ++k) {
    const cv::Point p = at(k);
    if (!inside.contains(p)) return ray;
    ray.end = p;
    if (boundary.at<std::uint8_t>(p) == 0) continue;
    ray.hit = p;
    if (refine == nullptr) return ray;
    // The dilated blob reaches ~radius pixels short of the edge: move on to the edge itself, or,
    // when the ray leaves the blob (or the image) first, to the edge pixel nearest the hit.
    bool refined = false;
    for (int j = k; !refined && inside.contains(at(j)) && boundary.at<std::uint8_t>(at(j)) != 0; ++j) {
      if (refine->at<std::uint8_t>(at(j)) != 0) {
        ray.hit = at(j);
        refined = true;
      }
    }
    if (!refined) ray.hit = nearest_nonzero(*refine, p, kRefineSearchPx).value_or(p);
    ray.end = *ray.hit;
    return ray;
  }
}

}  // namespace

std::vector<ImageRay> cast_rays(const cv::Mat& boundary, const cv::Mat* refine, cv::Point origin,
                                int num_rays, double fan_deg) {
  std::vector<ImageRay> rays;
  if (num_rays <= 0 || boundary.empty()) return rays;
  const double fan = fan_deg * M_PI / 180.0;
  const double step = num_rays > 1 ? fan / (num_rays - 1) : 0.0;
  rays.reserve(static_cast<std::size_t>(num_rays));
  for (int i = 0; i < num_rays; ++i) {
    const double angle = num_rays > 1 ? -0.5 * fan + step * i : 0.0;
    rays.push_back(cast_one_ray(boundary, refine, origin, angle));
  }
  return rays;
}

std::vector<FloorlineReading> rays_to_scan(const std::vector<ImageRay>& rays, const formats::CameraConfig& camera,
                                           const FloorlineConfig& config, int* beyond_horizon) {
  std::vector<FloorlineReading> scan;
  int dropped = 0;
  for (const auto& ray : rays) {
    if (!ray.hit) continue;
    const cv::Point px = *ray.hit;
    const auto point = back_project(px.x + 0.5, px.y + 0.5, camera);
    if (!point || point->range_m < config.min_range_m || point->range_m > config.max_range_m) {
      ++dropped;
      continue;
    }
    FloorlineReading reading;
    reading.range_m = point->range_m;
    reading.bearing_rad = point->bearing_rad;
    reading.covariance = range_bearing_covariance(*point, config.sigma_col_px, config.sigma_row_px);
    reading.sigma_range_m = std::sqrt(reading.covariance(0, 0));
    reading.sigma_bearing_rad = std::sqrt(reading.covariance(1, 1));
    reading.pixel = px;
    scan.push_back(reading);
  }
  if (beyond_horizon != nullptr) *beyond_horizon = dropped;
  return scan;
}

FloorlineResult extract_floorline(const cv::Mat& bgr, const formats::CameraConfig& camera,
                                  const FloorlineConfig& config) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("extract_floorline: expects a non-empty 8-bit 3-channel BGR image");
  }
  FloorlineResult result;
  auto& im = result.images;
  split_hsv(bgr, config.full_range_hue, im);                           // step 1
  im.edges = detect_edges(im.subtracted, config);                      // step 2
  im.opened = remove_small_components(im.edges, config.min_component_px);  // step 3
  im.dilated = dilate_disk(im.opened, config.dilate_radius_px);
  result.ray_origin = cv::Point(bgr.cols / 2, bgr.rows - 1);            // step 4
  result.rays = cast_rays(im.dilated, config.refine_to_edge ? &im.opened : nullptr, result.ray_origin,
                          config.num_rays, config.ray_fan_deg);
  result.rays_hit = static_cast<int>(std::count_if(result.rays.begin(), result.rays.end(),
                                                   [](const ImageRay& r) { return r.hit.has_value(); }));
  const bool same_size = camera.width == bgr.cols && camera.height == bgr.rows;  // step 5
  const formats::CameraConfig cam = same_size ? camera : camera.resized(bgr.cols, bgr.rows);
  result.scan = rays_to_scan(result.rays, cam, config, &result.beyond_horizon);
  return result;
}

}  // namespace texgrid::localize
