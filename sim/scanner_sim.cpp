#include "sim/scanner_sim.hpp"

#include <algorithm>
#include <cmath>

#include "sim/counter_rng.hpp"

namespace texgrid::sim {
namespace {

constexpr int kColumnsPerChunk = 64;  // bounds memory at paper scale (millions of rays per scan)

struct ScanGrid {
  int columns = 0, rows = 0;
  double step = 0.0, elevation0 = 0.0;
  Eigen::Vector3f direction(int c, int r) const {  // scanner frame
    const double azimuth = c * 2.0 * M_PI / columns, elevation = elevation0 + r * step;
    return Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                           std::sin(elevation))
        .cast<float>();
  }
};

ScanGrid scan_grid(const ScannerConfig& config) {
  ScanGrid g;
  g.step = config.angular_step_deg * M_PI / 180.0;
  g.columns = std::max(1, static_cast<int>(std::lround(2.0 * M_PI / g.step)));
  g.rows = std::max(1, static_cast<int>(std::floor(config.vertical_fov_deg * M_PI / 180.0 / g.step)) + 1);
  g.elevation0 = -0.5 * g.step * (g.rows - 1);
  return g;
}

}  // namespace

formats::ColorCloud simulate_scan(const render::TriangleScene& scene, const render::Lighting& lighting,
                                  const formats::Pose3& T_world_scanner, const ScannerConfig& config,
                                  std::uint64_t seed, std::uint64_t stream) {
  const ScanGrid grid = scan_grid(config);
  const Eigen::Matrix3f R = T_world_scanner.linear().cast<float>();
  const Eigen::Vector3f origin = T_world_scanner.translation().cast<float>();
  formats::ColorCloud cloud;
  std::vector<Eigen::Vector3f> local;
  std::vector<render::Ray> rays;
  std::vector<render::Hit> hits;
  for (int c0 = 0; c0 < grid.columns; c0 += kColumnsPerChunk) {
    // 1. One ray per (column, row) of this chunk; ray index = column * rows + row over the scan.
    const int c1 = std::min(grid.columns, c0 + kColumnsPerChunk);
    local.clear();
    rays.clear();
    for (int c = c0; c < c1; ++c) {
      for (int r = 0; r < grid.rows; ++r) {
        local.push_back(grid.direction(c, r));
        rays.push_back({origin, R * local.back(), static_cast<float>(config.min_range_m),
                        static_cast<float>(config.max_range_m)});
      }
    }
    // 2. Cast (glass is passed through, so a pane itself never returns).
    hits.resize(rays.size());
    scene.cast(rays, hits, {.pass_transparent = true, .coherent = false, .laser = true});
    // 3. Keep returns, add range noise drawn per ray index, shade.
    const std::uint64_t first = static_cast<std::uint64_t>(c0) * grid.rows;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const render::Hit& hit = hits[i];
      if (!hit.valid() || scene.material(hit).no_return) continue;
      const double range = hit.distance + config.range_sigma_m * counter_normal(seed, stream, first + i);
      cloud.points.push_back(local[i] * static_cast<float>(range));
      cloud.colors.push_back(render::to_rgb8(render::shade(hit, scene.materials(), lighting)));
      cloud.intensity.push_back(scene.material(hit).reflectance * std::abs(hit.normal.dot(rays[i].direction)));
    }
  }
  return cloud;
}

}  // namespace texgrid::sim
