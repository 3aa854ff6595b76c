#include "localize/floorline/floorline_sensor_model.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "localize/laser/laser_beams.hpp"

namespace texgrid::localize {

ImageSource image_file_source() {
  return [](const formats::CameraFrame& frame, const formats::RobotLog* log) {
    const auto path = frame.file.is_absolute() || log == nullptr ? frame.file : log->dir / frame.file;
    cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) spdlog::warn("{}: cannot read the camera image; step skipped", path.string());
    return image;
  };
}

FloorlineSensorModel::FloorlineSensorModel(const formats::Grid2D& grid, FloorlineModelConfig config,
                                           ImageSource images)
    : grid_(&grid), config_(std::move(config)), images_(std::move(images)),
      distance_(distance_to_occupied(grid, config_.max_distance_m)) {}

const formats::CameraFrame* FloorlineSensorModel::frame_for(const Observation& z) const {
  return nearest_camera_frame(z, config_.max_image_dt_s);
}

bool FloorlineSensorModel::accepts(const Observation& z) const { return frame_for(z) != nullptr; }

double FloorlineSensorModel::terms(const Observation& z) const {
  return std::max<double>(1.0, static_cast<double>(select(scan_for(z)).size()));
}

std::vector<FloorlineReading> FloorlineSensorModel::scan_for(const Observation& z) const {
  const formats::CameraFrame* frame = frame_for(z);
  if (frame == nullptr) return {};
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (cache_ && cache_->frame == frame && cache_->t == frame->t) return cache_->scan;
  const cv::Mat image = images_(*frame, z.log);
  const formats::CameraConfig camera =
      config_.camera.value_or(z.log != nullptr && z.log->camera ? *z.log->camera : formats::CameraConfig{});
  std::vector<FloorlineReading> scan;
  if (!image.empty() && image.type() == CV_8UC3) scan = extract_floorline(image, camera, config_.extraction).scan;
  cache_ = Cached{frame, frame->t, scan};
  return scan;
}

double FloorlineSensorModel::beam_sigma(const FloorlineReading& r) const {
  const double across = r.range_m * r.sigma_bearing_rad;
  return std::sqrt(config_.sigma_floor_m * config_.sigma_floor_m + r.sigma_range_m * r.sigma_range_m +
                   across * across);
}

std::vector<FloorlineReading> FloorlineSensorModel::select(const std::vector<FloorlineReading>& scan) const {
  std::vector<FloorlineReading> usable;
  for (const auto& r : scan)
    if (beam_sigma(r) <= config_.sigma_max_m) usable.push_back(r);
  if (config_.beams == 0 || usable.size() <= config_.beams) return usable;
  std::vector<FloorlineReading> picked;
  picked.reserve(config_.beams);
  const double step = static_cast<double>(usable.size()) / static_cast<double>(config_.beams);
  for (std::size_t k = 0; k < config_.beams; ++k) picked.push_back(usable[static_cast<std::size_t>(k * step)]);
  return picked;
}

double FloorlineSensorModel::score(const std::vector<FloorlineReading>& scan, const formats::Pose2& pose) const {
  const auto& g = *grid_;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double rand = config_.z_rand / config_.extraction.max_range_m;
  double sum = 0.0;
  for (const auto& r : scan) {
    const double ex = r.range_m * std::cos(r.bearing_rad), ey = r.range_m * std::sin(r.bearing_rad);
    const Eigen::Vector2i cell = g.world_to_cell({pose.x + c * ex - s * ey, pose.y + s * ex + c * ey});
    const double d = g.in_bounds(cell.x(), cell.y())
                         ? distance_[static_cast<std::size_t>(cell.y()) * g.width + cell.x()]
                         : config_.max_distance_m;
    sum += std::log(config_.z_hit * std::exp(log_gaussian(d, beam_sigma(r))) + rand);
  }
  return sum;
}

void FloorlineSensorModel::log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                                          std::span<double> out) const {
  const std::vector<FloorlineReading> beams = select(scan_for(z));
  for (std::size_t i = 0; i < poses.size(); ++i) out[i] = config_.likelihood_scale * score(beams, poses[i]);
}

}  // namespace texgrid::localize
