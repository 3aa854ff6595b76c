#pragma once
// A terrestrial colored laser scanner like the paper's Riegl LMS-Z390 + camera: 360 deg around,
// 80 deg vertical field of view, 6 mm range noise, no return from glass or absorbent surfaces,
// colors from the surface texture under the world lighting.
#include <cstdint>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"

namespace texgrid::sim {

struct ScannerConfig {
  double angular_step_deg = 0.5;    ///< horizontal and vertical step between beams [deg]
  double vertical_fov_deg = 80.0;   ///< symmetric about the horizon [deg]
  double range_sigma_m = 0.006;     ///< Gaussian range noise [m]
  double min_range_m = 0.5;         ///< closer returns are dropped [m]
  double max_range_m = 80.0;        ///< [m]
};

/// One scan from `T_world_scanner` (scanner frame z up). Points in the scanner frame with colors
/// and intensity (reflectance x cos incidence). Deterministic in (seed, stream).
formats::ColorCloud simulate_scan(const render::TriangleScene& scene, const render::Lighting& lighting,
                                  const formats::Pose3& T_world_scanner, const ScannerConfig& config,
                                  std::uint64_t seed, std::uint64_t stream);

}  // namespace texgrid::sim
