#pragma once
// The particle filter on the simulated lab loop with each scene experiments/camera_landscape_bench
// compares: the map's variants, the world's own mesh and the mixed scenes (camera_scene_variants.hpp).
#include <cstddef>
#include <optional>
#include <string>

#include "localize/core/sensor_model.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"
#include "testing/camera_sim.hpp"

namespace texgrid::bench {

struct TrackOptions {
  int seeds = 1;                      ///< filter runs per scene, 50 particles each
  int first_seed = 1;                 ///< the runs' seeds: first_seed, first_seed + 1, ...
  bool verbose = false;               ///< per run, the error after every update
  std::optional<std::size_t> only;    ///< the map variant of this index only (scene_variants())
  std::optional<double> sigma2;       ///< the score's sigma^2, else CameraScoreConfig's
  bool masked_gaps = false;           ///< GapScoring::kMask instead of the paper's inpainting
  std::optional<std::string> mesh;    ///< the world's mesh too: "point" or "area" one of them, else both
  std::optional<std::string> hybrid;  ///< per map variant the mixed scenes: "gaps", "map" or "colors"; "1": all
};

/// One line: mean / max XY error of the best lineage (and of the weighted mean) over the runs with
/// sensor model `m`, and how many updates were delayed.
void track(const test::CameraSimWorld& w, const localize::SensorModel& m, const TrackOptions& options,
           const std::string& name);

/// track() with the world's mesh (options.mesh), each map variant and per variant the mixed
/// scenes (options.hybrid).
void track_scenes(const test::CameraSimWorld& w, const render::TriangleScene& mesh, const render::Lighting& lighting,
                  const TrackOptions& options);

}  // namespace texgrid::bench
