#include "sim/scanner_sim.hpp"

#include <cmath>

#include "sim/counter_rng.hpp"

namespace texgrid::sim {

formats::ColorCloud simulate_scan(const render::TriangleScene& scene, const render::Lighting& lighting,
                                  const formats::Pose3& T_world_scanner, const ScannerConfig& config,
                                  std::uint64_t seed, std::uint64_t stream) {
  const double step = config.angular_step_deg * M_PI / 180.0;
  const int columns = std::max(1, static_cast<int>(std::lround(2.0 * M_PI / step)));
  const int rows = std::max(1, static_cast<int>(std::floor(config.vertical_fov_deg * M_PI / 180.0 / step)) + 1);
  const double elevation0 = -0.5 * step * (rows - 1);
  const Eigen::Matrix3f R = T_world_scanner.linear().cast<float>();
  const Eigen::Vector3f origin = T_world_scanner.translation().cast<float>();

  // 1. One ray per (column, row), directions in the scanner frame.
  std::vector<Eigen::Vector3f> local(static_cast<std::size_t>(columns) * rows);
  std::vector<render::Ray> rays(local.size());
  for (int c = 0; c < columns; ++c) {
    const double azimuth = c * 2.0 * M_PI / columns;
    for (int r = 0; r < rows; ++r) {
      const double elevation = elevation0 + r * step;
      const std::size_t i = static_cast<std::size_t>(c) * rows + r;
      local[i] = Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                 std::sin(elevation))
                     .cast<float>();
      rays[i] = {origin, R * local[i], static_cast<float>(config.min_range_m), static_cast<float>(config.max_range_m)};
    }
  }
  // 2. Cast (glass is passed through, so a pane itself never returns).
  const std::vector<render::Hit> hits = scene.cast(rays);

  // 3. Keep returns, add range noise drawn per ray index, shade.
  formats::ColorCloud cloud;
  cloud.reserve(hits.size());
  for (std::size_t i = 0; i < hits.size(); ++i) {
    const render::Hit& hit = hits[i];
    if (!hit.valid()) continue;
    const render::Material& material = scene.material(hit);
    if (material.no_return) continue;
    const double range = hit.distance + config.range_sigma_m * counter_normal(seed, stream, i);
    cloud.points.push_back(local[i] * static_cast<float>(range));
    cloud.colors.push_back(render::to_rgb8(render::shade(hit, scene.materials(), lighting)));
    cloud.intensity.push_back(material.reflectance * std::abs(hit.normal.dot(rays[i].direction)));
  }
  return cloud;
}

}  // namespace texgrid::sim
