#include "sim/robot_sim.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "render/camera.hpp"
#include "sim/counter_rng.hpp"

namespace texgrid::sim {
namespace {

using formats::Pose2;

constexpr std::uint64_t kLaserStream = 1'000'000;
constexpr std::uint64_t kImageStream = 2'000'000;

void add_noise(cv::Mat& image, double sigma, std::uint64_t seed, std::uint64_t stream) {
  tbb::parallel_for(0, image.rows, [&](int row) {
    for (int col = 0; col < image.cols; ++col) {
      cv::Vec3b& px = image.at<cv::Vec3b>(row, col);
      for (int ch = 0; ch < 3; ++ch) {
        const auto index = (static_cast<std::uint64_t>(row) * image.cols + col) * 3 + ch;
        const double v = px[ch] + sigma * counter_normal(seed, stream, index);
        px[ch] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  });
}

/// One laser scan and one camera image at the true pose, logged with the odometry pose.
void capture_frame(const render::TriangleScene& scene, const render::Lighting& lighting, const RobotConfig& config,
                   std::uint64_t seed, double floor_z, double t, const Pose2& truth, const Pose2& odometry,
                   RobotRun& run) {
  const std::size_t frame = run.log.scans.size();
  const double fov = config.laser.fov_deg * M_PI / 180.0;
  formats::LaserScan scan;
  scan.t = t;
  scan.start_angle = -0.5 * fov;
  scan.angular_resolution = fov / std::max(1, config.laser.beams - 1);
  scan.max_range = config.laser.max_range_m;
  scan.ranges = simulate_laser(scene, truth, config.laser, seed, kLaserStream + frame, floor_z);
  scan.robot_pose = odometry;
  scan.laser_pose = formats::compose(odometry, {config.laser.x_m, 0.0, 0.0});
  run.log.scans.push_back(std::move(scan));
  formats::Pose3 T_world_base = formats::to_pose3(truth);
  T_world_base.translation().z() += floor_z;
  const formats::Pose3 T_world_camera = T_world_base * config.camera.T_base_camera();
  cv::Mat image = render::render_image(scene, lighting, config.camera, T_world_camera);
  add_noise(image, config.image_noise_sigma, seed, kImageStream + frame);
  run.images.push_back(image);
  run.log.images.push_back({t, fmt::format("images/frame_{:04d}.png", frame), odometry});
  run.log.groundtruth.push_back({t, T_world_base});
}

}  // namespace

std::vector<Pose2> waypoint_path(const std::vector<Eigen::Vector2d>& waypoints, const RobotConfig& config) {
  std::vector<Pose2> path;
  if (waypoints.size() < 2) return path;
  const Eigen::Vector2d d0 = waypoints[1] - waypoints[0];
  Pose2 pose{waypoints[0].x(), waypoints[0].y(), std::atan2(d0.y(), d0.x())};
  path.push_back(pose);
  const double max_turn = config.step_deg * M_PI / 180.0;
  for (std::size_t i = 1; i <= waypoints.size(); ++i) {
    const Eigen::Vector2d target = waypoints[i % waypoints.size()];
    const Eigen::Vector2d start(pose.x, pose.y);
    const Eigen::Vector2d d = target - start;
    const double turn = formats::wrap_angle(std::atan2(d.y(), d.x()) - pose.yaw);
    const int turn_steps = static_cast<int>(std::ceil(std::abs(turn) / max_turn));
    const double yaw0 = pose.yaw;
    for (int k = 1; k <= turn_steps; ++k) {
      pose.yaw = formats::wrap_angle(yaw0 + turn * k / turn_steps);
      path.push_back(pose);
    }
    const int drive_steps = static_cast<int>(std::ceil(d.norm() / config.step_m));
    for (int k = 1; k <= drive_steps; ++k) {
      const Eigen::Vector2d p = start + d * (double(k) / drive_steps);
      pose.x = p.x();
      pose.y = p.y();
      path.push_back(pose);
    }
  }
  return path;
}

std::vector<float> simulate_laser(const render::TriangleScene& scene, const Pose2& T_world_base,
                                  const LaserConfig& laser, std::uint64_t seed, std::uint64_t stream,
                                  double floor_z_m) {
  const Pose2 at = formats::compose(T_world_base, {laser.x_m, 0.0, 0.0});
  const double fov = laser.fov_deg * M_PI / 180.0;
  std::vector<render::Ray> rays(static_cast<std::size_t>(laser.beams));
  for (int i = 0; i < laser.beams; ++i) {
    const double bearing = at.yaw - 0.5 * fov + fov * i / std::max(1, laser.beams - 1);
    rays[i] = {Eigen::Vector3f(static_cast<float>(at.x), static_cast<float>(at.y), static_cast<float>(floor_z_m + laser.height_m)),
               Eigen::Vector3f(static_cast<float>(std::cos(bearing)), static_cast<float>(std::sin(bearing)), 0.0f),
               0.0f, static_cast<float>(laser.max_range_m)};
  }
  const std::vector<render::Hit> hits = scene.cast(rays, {.pass_transparent = true, .coherent = false, .laser = true});
  std::vector<float> ranges(hits.size(), static_cast<float>(laser.max_range_m));
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].valid() || scene.material(hits[i]).no_return) continue;
    const double r = hits[i].distance;
    const double sigma = r < 1.0 ? laser.sigma_m : laser.sigma_fraction * r;
    const double noisy = r + sigma * counter_normal(seed, stream, i);
    ranges[i] = static_cast<float>(std::clamp(noisy, 0.0, laser.max_range_m));
  }
  return ranges;
}

RobotRun simulate_robot(const render::TriangleScene& scene, const render::Lighting& lighting,
                        const std::vector<Eigen::Vector2d>& waypoints, const RobotConfig& config, std::uint64_t seed,
                        const std::function<void(double)>& progress, double floor_z_m) {
  RobotRun run;
  std::mt19937_64 rng(seed ^ 0x0D0E7E7ull);
  const std::vector<Pose2> truth = waypoint_path(waypoints, config);
  const std::vector<Pose2> odometry = simulate_odometry(truth, config.motion, rng);
  run.log.camera = config.camera;
  double t = 0.0, since_distance = 0.0, since_turn = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      const Pose2 step = formats::between(truth[i], truth[i - 1]);
      const double dist = std::hypot(step.x, step.y), turn = std::abs(step.yaw);
      t += std::max(dist / config.speed_mps, turn / config.turn_rate_rps);
      since_distance += dist;
      since_turn += turn;
    }
    const double dt = i > 0 ? t - run.log.odometry.back().t : 0.0;
    const Pose2 delta = i > 0 ? formats::between(odometry[i], odometry[i - 1]) : Pose2{};
    run.log.odometry.push_back({t, odometry[i], dt > 0 ? std::hypot(delta.x, delta.y) / dt : 0.0,
                                dt > 0 ? delta.yaw / dt : 0.0});
    run.path.push_back(truth[i]);
    const bool frame_due = i == 0 || since_distance >= config.frame_distance_m - 1e-9 ||
                           since_turn >= config.frame_turn_deg * M_PI / 180.0 - 1e-9;
    if (!frame_due) continue;
    since_distance = since_turn = 0.0;
    capture_frame(scene, lighting, config, seed, floor_z_m, t, truth[i], odometry[i], run);
    if (progress) progress(double(i + 1) / truth.size());
    if (config.max_frames > 0 && static_cast<int>(run.log.scans.size()) >= config.max_frames) break;
  }
  return run;
}

}  // namespace texgrid::sim
