#include "cli/runner/stage_kind.hpp"

#include <algorithm>
#include <array>

#include "cli/runner/stage_summary.hpp"

namespace texgrid::pipeline {

namespace {

constexpr std::array<StageKind, 9> kKinds = {{
    {"simulate", "texgrid simulate", "simulate: {world, preset, seed} (SimulateSpec)", "the world YAML",
     "scans.yaml + scan clouds, robot/ (odometry, laser, camera frames, groundtruth.tum)", summarize_scans,
     scans_summary_line},
    {"ingest", "texgrid ingest rgbd", "inputs: {rgbd}", "an RGB-D frame folder", "scans.yaml + scan clouds",
     summarize_scans, scans_summary_line},
    {"register", "texgrid register", "register: {method, level, voxel, ...} (cli::RegisterOptions)", "scans.yaml and its scan folder",
     "scans.yaml with registered poses and a registration block (register: {tasks: N}: register-map/grown.json, "
     "register/pairs_I.json)", summarize_scans, registration_summary_line},
    {"build", "texgrid build (one stage per backend)", "build: {backends, resolution, max_range} (GridConfig)",
     "the (registered) scans.yaml and the scan folder", "map.yaml + the backend's grid file", summarize_map,
     map_summary_line},
    {"floor", "texgrid floor", "floor: {z_min, z_max, floor_z, ...} (FloorConfig in cli::FloorOptions)", "the build stage's map (linked into the stage)",
     "the map + floor.yaml/.pgm (map_server) and floor PNGs", summarize_floor, floor_summary_line},
    {"mesh", "texgrid mesh (one per style)", "mesh: {styles, format}", "the build stage's map",
     "map_STYLE.FORMAT (glb, ply, obj)", summarize_mesh, mesh_summary_line},
    {"localize", "texgrid localize", "localize: [{sensor, particles, global, seed, name, model, ...}] (LocalizerConfig, SensorConfig)",
     "the first backend's floor stage and the robot log",
     "summary.json, trajectory_best.tum, trajectory_mean.tum, dead_reckoning.tum, plots/", summarize_localization,
     localization_summary_line},
    {"sweep", "texgrid localize (per sensor, count, seed) + texgrid disagreement",
     "sweep: {sensors, reference, particles, seeds, model, ...} (SweepSpec)", "the floor stage and the robot log",
     "SENSOR_pN_sK/ runs, disagreement.json, disagreement.png", summarize_sweep, sweep_summary_line},
    {"eval", "texgrid eval + texgrid plot", "eval: true|false",
     "the localize stages' trajectories and the ground truth when the log has one",
     "NAME_vs_truth.json, NAME_vs_laser.json, all_sensors.png, errors_vs_truth.png", summarize_eval,
     eval_summary_line},
}};

constexpr StageKind kUnknown = {"", "", "", "", "", summarize_nothing, generic_summary_line};

}  // namespace

std::span<const StageKind> stage_kinds() { return kKinds; }

const StageKind& stage_kind(std::string_view name) {
  const auto it = std::find_if(kKinds.begin(), kKinds.end(), [&](const StageKind& k) { return k.name == name; });
  return it == kKinds.end() ? kUnknown : *it;
}

}  // namespace texgrid::pipeline
