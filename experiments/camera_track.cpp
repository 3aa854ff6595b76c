#include "experiments/camera_track.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>

#include "experiments/camera_scene_variants.hpp"

namespace texgrid::bench {
namespace {

/// Where along the run the error grows: the best lineage's XY error after every update [cm].
void print_errors_along(const test::CameraSimWorld& w, const localize::LocalizationResult& r, int seed,
                        const localize::TrajectoryErrors& e) {
  fmt::print("  seed {} mean {:.3f} max {:.3f}; error per update [cm]:", seed, e.mean_xy, e.max_xy);
  for (std::size_t i = 0; i < r.best.size(); ++i) {
    const auto t = localize::pose_at(w.run.log.groundtruth, r.best[i].t, 0.05);
    const Eigen::Vector2d xy = r.best[i].pose.translation().head<2>();
    if (t) fmt::print(" {:.0f}", 100 * std::hypot(xy.x() - t->x, xy.y() - t->y));
  }
  fmt::print("\n");
}

/// The mixed scenes of map variant `m` that options.hybrid names.
void track_hybrids(const test::CameraSimWorld& w, const localize::CameraSensorModel& m, const render::TriangleScene& mesh,
                   const render::Lighting& lighting, const TrackOptions& options) {
  const std::string& which = *options.hybrid;
  const auto in = localize::scene_input(w.grid);
  using Mode = HybridModel::Mode;
  const auto hybrid = [&](Mode mode, const render::VoxelSceneInput* voxels, const char* name) {
    track(w, HybridModel(m, mesh, lighting, w.run, mode, voxels), options, name);
  };
  if (which == "1" || which == "gaps") hybrid(Mode::kMeshWithGaps, nullptr, "mesh+gaps");
  if (which == "1" || which == "map") hybrid(Mode::kMapWithMeshInGaps, nullptr, "map+mesh");
  if (which == "1" || which == "colors") hybrid(Mode::kMapColorsOnMesh, &in, "mapcol@mesh");
}

}  // namespace

void track(const test::CameraSimWorld& w, const localize::SensorModel& m, const TrackOptions& options,
           const std::string& name) {
  const int seeds = options.seeds, first = options.first_seed;
  double mean = 0, max = 0, delayed = 0, wmean = 0, wmax = 0;
  for (int seed = first; seed < first + seeds; ++seed) {
    const auto r = test::run_filter(w, m, test::fixed_filter(50), std::uint64_t(seed));
    const auto e = test::errors(r.best, w.run.log.groundtruth);
    const auto em = test::errors(r.mean, w.run.log.groundtruth);
    if (!e || !em) continue;
    mean += e->mean_xy / seeds, max = std::max(max, e->max_xy);
    wmean += em->mean_xy / seeds, wmax = std::max(wmax, em->max_xy);
    if (options.verbose) print_errors_along(w, r, seed, *e);
    for (std::size_t i = 1; i < r.steps.size(); ++i) delayed += r.steps[i].stats.resampling_delayed ? 1.0 / seeds : 0.0;
  }
  fmt::print("track {:>11}: {} seeds, 50 particles, camera vs truth: mean {:.3f} m, max {:.3f} m (weighted mean: {:.3f} / "
             "{:.3f} m), {:.1f} of {} updates delayed\n",
             name, seeds, mean, max, wmean, wmax, delayed, w.run.log.scans.size() - 1);
  std::fflush(stdout);
}

void track_scenes(const test::CameraSimWorld& w, const render::TriangleScene& mesh, const render::Lighting& lighting,
                  const TrackOptions& options) {
  localize::CameraModelConfig config;
  if (options.sigma2) config.score.sigma2 = *options.sigma2, config.score.temperature = localize::Temperature::kConstant;
  if (options.masked_gaps) config.score.gaps = localize::GapScoring::kMask;
  if (options.mesh) {  // the world's mesh instead of the map
    const std::string& which = *options.mesh;
    if (which != "area") track(w, MeshCameraModel(mesh, lighting, w.run, config.score, false), options, "mesh-point");
    if (which != "point") track(w, MeshCameraModel(mesh, lighting, w.run, config.score, true), options, "mesh-area");
  }
  const auto variants = scene_variants();
  for (std::size_t k = 0; k < variants.size(); ++k) {
    if (options.only && *options.only != k) continue;
    const localize::CameraSensorModel m(build_scene(w.grid, variants[k]), test::in_memory_images(w.run, config));
    track(w, m, options, variant_name(variants[k]));
    if (options.hybrid) track_hybrids(w, m, mesh, lighting, options);  // which part of the map limits tracking
  }
}

}  // namespace texgrid::bench
