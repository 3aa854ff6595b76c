#include "cli/runner/stage_plan.hpp"

#include <fmt/format.h>

#include "cli/runner/stage_args.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

std::string out(const std::string& file = "") {
  return file.empty() ? std::string(kStageOut) : std::string(kStageOut) + "/" + file;
}

void append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

fs::path laser_tum(const std::vector<std::pair<std::string, fs::path>>& trajectories) {
  for (const auto& [name, tum] : trajectories)
    if (name == "laser") return tum;
  return {};
}


/// The seed paper's Fig. 3: every (sensor, particle count, seed) localized into a subfolder, then
/// `texgrid disagreement` over all of them.
StagePlan plan_sweep(const SweepSpec& sweep, const fs::path& map, const fs::path& robot) {
  StagePlan stage{"sweep", "sweep", {}, {map, robot}, {}};
  std::vector<localize::SensorKind> sensors = sweep.sensors;
  sensors.push_back(sweep.reference);
  std::vector<std::string> disagreement = {"disagreement"};
  for (const auto kind : sensors)
    for (const int n : sweep.particles)
      for (int seed = 1; seed <= sweep.seeds; ++seed) {
        const std::string run = out(fmt::format("{}_p{}_s{}", localize::sensor_kind_name(kind), n, seed));
        localize::LocalizerConfig config = sweep.config;
        config.filter.particles.initial = static_cast<std::size_t>(n);
        auto args = localize_args({map, robot, run, kind, static_cast<std::uint64_t>(seed), false, &config, &sweep.models});
        append(args, sweep.args);
        stage.commands.push_back({args, ""});
        disagreement.push_back(run);
      }
  std::string joined;
  for (const auto s : sweep.sensors) joined += (joined.empty() ? "" : ",") + std::string(localize::sensor_kind_name(s));
  append(disagreement, {"--sensor", joined, "--reference", localize::sensor_kind_name(sweep.reference), "-o", out("disagreement.png"), "--json"});
  stage.commands.push_back({disagreement, "disagreement.json"});
  return stage;
}

/// Every run against the ground truth (and camera / floorline against laser, the Fig. 3 measure),
/// plus one picture of every sensor over the map and their errors over time.
StagePlan plan_eval(const std::vector<std::pair<std::string, fs::path>>& trajectories,
                    const std::vector<std::pair<std::string, fs::path>>& runs, const fs::path& map,
                    const fs::path& groundtruth) {
  StagePlan eval{"eval", "eval", {}, {}, {}};
  for (const auto& [name, tum] : trajectories) {
    eval.inputs.push_back(tum);
    if (!groundtruth.empty())
      eval.commands.push_back({{"eval", tum.string(), groundtruth.string(), "--json"}, name + "_vs_truth.json"});
  }
  if (!groundtruth.empty()) eval.inputs.push_back(groundtruth);
  const fs::path laser = laser_tum(trajectories);
  const bool has_laser = !laser.empty();
  for (const auto& [name, tum] : trajectories)
    if (has_laser && (name == "camera" || name == "floorline"))
      eval.commands.push_back({{"eval", tum.string(), laser.string(), "--json"},
                               name + "_vs_laser.json"});
  if (runs.empty()) return eval;
  std::vector<std::string> paths = {"--path", "dead_reckoning=" + (runs.front().second / "dead_reckoning.tum").string()};
  for (const auto& [name, folder] : runs) append(paths, {"--path", name + "=" + (folder / "trajectory_best.tum").string()});
  if (!groundtruth.empty()) {
    std::vector<std::string> args = {"plot", "--map", map.string(), "--truth", groundtruth.string(),
                                     "-o", out("all_sensors.png"), "--errors", out("errors_vs_truth.png")};
    append(args, paths);
    eval.commands.push_back({args, ""});
  }
  if (has_laser && runs.size() > 1) {
    std::vector<std::string> args = {"plot", "--reference", "laser", "--errors", out("disagreement_vs_laser.png")};
    append(args, std::vector<std::string>(paths.begin() + 2, paths.end()));
    eval.commands.push_back({args, ""});
  }
  return eval;
}

}  // namespace

std::vector<StagePlan> plan_pipeline(const PipelineSpec& spec, const fs::path& workdir_in) {
  const fs::path workdir = fs::absolute(workdir_in);
  std::vector<StagePlan> stages;
  fs::path scans = spec.scans;
  fs::path robot = spec.robot;
  fs::path groundtruth;

  if (spec.simulate) {
    const auto& sim = *spec.simulate;
    stages.push_back({"simulate", "simulate", {{simulate_args(sim, out()), ""}}, {sim.world}, {}});
    scans = workdir / "simulate" / "scans.yaml";
    robot = workdir / "simulate" / "robot";
    groundtruth = robot / "groundtruth.tum";
  } else if (!spec.rgbd.empty()) {
    stages.push_back({"ingest", "ingest", {{{"ingest", "rgbd", spec.rgbd.string(), "-o", out("scans.yaml")}, ""}},
                      {spec.rgbd}, {}});
    scans = workdir / "ingest" / "scans.yaml";
  }
  if (!robot.empty() && !spec.simulate && fs::exists(robot / "groundtruth.tum")) groundtruth = robot / "groundtruth.tum";
  const fs::path scans_dir = scans.parent_path();

  if (spec.register_scans) {
    StagePlan reg{"register", "register", {}, {scans_dir}, {}};
    cli::RegisterOptions options = spec.registration;
    options.scans = scans.string();
    options.out = out("scans.yaml");
    auto args = register_args(options);
    // raw `args` of older files go before --level, where the runner always typed them
    const auto at = options.level ? args.end() - 1 : args.end();
    args.insert(at, spec.register_args.begin(), spec.register_args.end());
    reg.commands.push_back({args, ""});
    stages.push_back(std::move(reg));
    scans = workdir / "register" / "scans.yaml";
  }

  for (const auto& backend : spec.backends) {
    const auto args = build_args(spec.grid, backend, scans, out());
    // the registered scans.yaml points at the scan files beside the original one
    stages.push_back({"build-" + backend, "build", {{args, ""}}, {scans.parent_path(), scans_dir}, {}});
    const fs::path map = workdir / ("build-" + backend);

    cli::FloorOptions floor = spec.floor;
    floor.map_dir = out();
    auto floor_command = floor_args(floor);
    append(floor_command, spec.floor_args);
    stages.push_back({"floor-" + backend, "floor", {{floor_command, ""}}, {map}, map});

    StagePlan mesh{"mesh-" + backend, "mesh", {}, {map}, {}};
    for (const auto& style : spec.mesh_styles)
      mesh.commands.push_back(
          {mesh_args(map, out(fmt::format("map_{}.{}", style, spec.mesh_format)), style), ""});
    stages.push_back(std::move(mesh));
  }

  if (robot.empty() || (spec.localize.empty() && !spec.sweep)) return stages;
  const fs::path map = workdir / ("floor-" + spec.backends.front());
  std::vector<std::pair<std::string, fs::path>> runs;  // non-global runs: name -> localize folder
  std::vector<std::pair<std::string, fs::path>> trajectories;
  for (const auto& run : spec.localize) {
    auto args = localize_args({map, robot, out(), run.sensor, run.seed, true, &run.config, &run.models});
    append(args, run.args);
    stages.push_back({"localize-" + run.name, "localize", {{args, ""}}, {map, robot}, {}});
    const fs::path folder = workdir / ("localize-" + run.name);
    trajectories.emplace_back(run.name, folder / "trajectory_best.tum");
    if (!run.config.global) runs.emplace_back(run.name, folder);
  }
  if (spec.sweep) stages.push_back(plan_sweep(*spec.sweep, map, robot));
  if (spec.eval) {
    StagePlan eval = plan_eval(trajectories, runs, map, groundtruth);
    if (!eval.commands.empty()) stages.push_back(std::move(eval));
  }
  return stages;
}

}  // namespace texgrid::pipeline
