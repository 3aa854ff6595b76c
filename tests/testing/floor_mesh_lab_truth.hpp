#pragma once
// The simulated world's true floor plan at a map's cells, restricted to what the scanner stations
// could see: the reference the lab's floor map is scored against.
//   occupied: a world surface inside the height band that a beam of the scanner's actual pattern
//             (its angular step, noise-free) hits first from some station: a cell no beam reaches
//             holds no information a map could use. The cell is the one just *behind* the hit, i.e.
//             inside the solid, so a face lying on a cell boundary (the lab's walls sit on the 5 cm
//             lattice) belongs to one cell.
//   solid:    cells reaching inside an object's material in the band (a wall's thickness, a box),
//             or holding a face: occupied there is right but not required, as noise puts points
//             behind a face, and faces between two beams may be filled in from their neighbours.
//   free:     no surface crosses the cell's interior inside the band, and the band column above the
//             cell centre is in line of sight of some station (any of three heights in the band).
//   neither:  outside the mapped area (behind walls and furniture, beyond the field of view).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/pose.hpp"
#include "render/triangle_scene.hpp"
#include "sim/scanner_sim.hpp"

namespace texgrid::test {

struct FloorTruth {
  std::vector<std::uint8_t> occupied, solid, free;  ///< per map cell (Grid2D layout); solid includes occupied
  std::size_t visible_samples = 0, band_samples = 0;
};

/// Casts laser rays from the stations to `targets`; visible[i] = some station's first return is
/// target i itself (within 2 mm), from a surface that returns light, inside the field of view.
inline std::vector<std::uint8_t> visible_from(const render::TriangleScene& scene, const std::vector<formats::Pose3>& stations,
                                              const std::vector<Eigen::Vector3f>& targets, const sim::ScannerConfig& scanner,
                                              bool target_is_surface, std::vector<Eigen::Vector3f>* ray_dir = nullptr) {
  std::vector<std::uint8_t> visible(targets.size(), 0);
  if (ray_dir) ray_dir->assign(targets.size(), Eigen::Vector3f::Zero());
  const double min_elevation = -0.5 * scanner.vertical_fov_deg * M_PI / 180.0;
  std::vector<render::Ray> rays(targets.size());
  for (const auto& T : stations) {
    const Eigen::Vector3f origin = T.translation().cast<float>();
    const Eigen::Matrix3f R_scanner_world = T.linear().transpose().cast<float>();
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Eigen::Vector3f d = targets[i] - origin;
      rays[i] = {origin, d.normalized(), 0.0f, d.norm() + 0.002f};
    }
    const auto hits = scene.cast(rays, {.pass_transparent = true, .coherent = false, .laser = true});
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const float range = (targets[i] - origin).norm();
      const Eigen::Vector3f local = R_scanner_world * rays[i].direction;
      const bool in_view = std::asin(std::clamp(local.z(), -1.0f, 1.0f)) >= min_elevation && range >= scanner.min_range_m &&
                           range <= scanner.max_range_m;
      const bool clear = target_is_surface
                             ? hits[i].valid() && hits[i].distance >= range - 0.002f && !scene.material(hits[i]).no_return
                             : !hits[i].valid() || hits[i].distance >= range - 0.002f;
      if (!in_view || !clear || visible[i]) continue;
      visible[i] = 1;
      if (ray_dir) (*ray_dir)[i] = rays[i].direction;
    }
  }
  return visible;
}

/// Whether each point lies inside a closed object: along x or along y, the first surface both ways
/// is left through its back (the world's boxes wind outward; along a wall, the first surface may be
/// the front of the wall it meets at a corner).
inline std::vector<std::uint8_t> inside_solid(const render::TriangleScene& scene, const std::vector<Eigen::Vector3f>& points) {
  const Eigen::Vector3f axes[4] = {Eigen::Vector3f::UnitX(), -Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(),
                                   -Eigen::Vector3f::UnitY()};
  std::vector<render::Ray> rays;
  rays.reserve(4 * points.size());
  for (const auto& p : points) {
    for (const auto& d : axes) rays.push_back({p, d, 0.0f, 100.0f});
  }
  const auto hits = scene.cast(rays, {.pass_transparent = false, .coherent = false, .laser = false});
  const auto& v = scene.mesh().vertices;
  std::vector<std::uint8_t> inside(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool exits[4] = {};
    for (std::size_t j = 0; j < 4; ++j) {
      const render::Hit& hit = hits[4 * i + j];
      if (!hit.valid()) continue;
      const Eigen::Vector3i t = scene.mesh().triangles[hit.triangle];
      exits[j] = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).dot(rays[4 * i + j].direction) > 0.0f;
    }
    inside[i] = (exits[0] && exits[1]) || (exits[2] && exits[3]);
  }
  return inside;
}

/// Points every `step` metres over every world triangle that reaches into [z_lo, z_hi].
inline std::vector<Eigen::Vector3f> band_surface_samples(const render::TriangleMesh& mesh, double z_lo, double z_hi, double step) {
  std::vector<Eigen::Vector3f> samples;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f p0 = mesh.vertices[t[0]], p1 = mesh.vertices[t[1]], p2 = mesh.vertices[t[2]];
    if (std::max({p0.z(), p1.z(), p2.z()}) < z_lo || std::min({p0.z(), p1.z(), p2.z()}) > z_hi) continue;
    const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / step)));
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3f q = p0 + (p1 - p0) * (float(i) / n) + (p2 - p0) * (float(j) / n);
        if (q.z() >= z_lo && q.z() <= z_hi) samples.push_back(q);
      }
    }
  }
  return samples;
}

inline FloorTruth true_floor_plan(const render::TriangleScene& scene, const std::vector<formats::Pose3>& stations,
                                  const formats::Grid2D& map, double z_lo, double z_hi,
                                  const sim::ScannerConfig& scanner = {}) {
  FloorTruth truth;
  const std::size_t n = map.cells.size();
  truth.occupied.assign(n, 0);
  truth.free.assign(n, 0);
  truth.solid.assign(n, 0);
  std::vector<std::uint8_t> surface(n, 0);  // a band surface crosses the cell's interior
  const auto cell_of = [&](const Eigen::Vector2d& p) -> std::ptrdiff_t {
    const Eigen::Vector2i c = map.world_to_cell(p);
    return map.in_bounds(c.x(), c.y()) ? static_cast<std::ptrdiff_t>(c.y()) * map.width + c.x() : -1;
  };
  // 1. Surfaces in the band: visible ones mark the cells just behind them solid.
  const auto samples = band_surface_samples(scene.mesh(), z_lo, z_hi, 0.01);
  truth.band_samples = samples.size();
  std::vector<Eigen::Vector3f> direction;
  const auto visible = visible_from(scene, stations, samples, scanner, true, &direction);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector2d p = samples[i].head<2>().cast<double>();
    const Eigen::Vector2i c = map.world_to_cell(p);
    const Eigen::Vector2d lo = map.cell_center(c.x(), c.y()) - Eigen::Vector2d::Constant(0.5 * map.resolution);
    const Eigen::Vector2d off = p - lo;
    const bool interior = off.minCoeff() > 1e-4 && off.maxCoeff() < map.resolution - 1e-4;
    if (const auto k = cell_of(p); k >= 0 && interior) surface[k] = 1;
    if (!visible[i]) continue;
    ++truth.visible_samples;
    const Eigen::Vector2d d = direction[i].head<2>().cast<double>();
    if (const auto k = cell_of(p + 1e-3 * d); k >= 0) truth.solid[k] = 1;
  }
  // 2. What the beams hit: the cell just behind each noise-free return in the band.
  sim::ScannerConfig exact = scanner;
  exact.range_sigma_m = 0.0;
  for (const auto& T : stations) {
    const formats::ColorCloud hits = sim::simulate_scan(scene, render::Lighting{}, T, exact, 0, 0);
    const Eigen::Vector3f origin = T.translation().cast<float>();
    for (const Eigen::Vector3f& local : hits.points) {
      const Eigen::Vector3f p = T.cast<float>() * local;
      if (p.z() < z_lo || p.z() > z_hi) continue;
      const Eigen::Vector2d d = (p - origin).head<2>().normalized().cast<double>();
      if (const auto k = cell_of(p.head<2>().cast<double>() + 1e-3 * d); k >= 0) truth.occupied[k] = truth.solid[k] = 1;
    }
  }
  // 3. Cells reaching inside material: any of five points across the cell at two band heights.
  constexpr int kSamples = 10;
  std::vector<Eigen::Vector3f> probes;
  probes.reserve(kSamples * n);
  const double q = 0.45 * map.resolution;
  for (int iy = 0; iy < map.height; ++iy) {
    for (int ix = 0; ix < map.width; ++ix) {
      const Eigen::Vector2d c = map.cell_center(ix, iy);
      for (const double z : {z_lo + 0.02, 0.5 * (z_lo + z_hi)}) {
        for (const auto& [ox, oy] : {std::pair{0.0, 0.0}, {-q, -q}, {q, -q}, {q, q}, {-q, q}})
          probes.emplace_back(float(c.x() + ox), float(c.y() + oy), float(z));
      }
    }
  }
  const auto inside = inside_solid(scene, probes);
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < kSamples; ++j) truth.solid[k] = truth.solid[k] || inside[kSamples * k + j];
  }
  // 4. Free: the band column above the cell centre is in line of sight and holds no surface.
  const double heights[3] = {z_lo + 0.01, 0.5 * (z_lo + z_hi), z_hi - 0.01};
  std::vector<Eigen::Vector3f> targets;
  targets.reserve(3 * n);
  for (int iy = 0; iy < map.height; ++iy) {
    for (int ix = 0; ix < map.width; ++ix) {
      const Eigen::Vector2d c = map.cell_center(ix, iy);
      for (const double z : heights) targets.emplace_back(c.x(), c.y(), z);
    }
  }
  const auto seen = visible_from(scene, stations, targets, scanner, false);
  for (std::size_t k = 0; k < n; ++k) {
    const bool column_seen = seen[3 * k] || seen[3 * k + 1] || seen[3 * k + 2];
    truth.free[k] = column_seen && !surface[k] && !truth.solid[k];
  }
  return truth;
}

}  // namespace texgrid::test
