#include "cli/runner/stage_plan.hpp"

#include <fmt/format.h>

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
        const std::string sensor = localize::sensor_kind_name(kind);
        const std::string run = out(fmt::format("{}_p{}_s{}", sensor, n, seed));
        std::vector<std::string> args = {"localize", map.string(), robot.string(), "--sensor", sensor, "--particles",
                                         std::to_string(n), "--seed", std::to_string(seed), "--no-plots", "-o", run};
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
    stages.push_back({"simulate", "simulate",
                      {{{"simulate", sim.world.string(), "-o", out(), "--seed", std::to_string(sim.seed),
                         "--preset", sim.preset},
                        ""}},
                      {sim.world},
                      {}});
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
    std::vector<std::string> args = {"register", scans.string(), "-o", out("scans.yaml"), "--method",
                                     spec.register_method};
    append(args, spec.register_args);
    if (spec.register_level) args.push_back("--level");
    reg.commands.push_back({args, ""});
    stages.push_back(std::move(reg));
    scans = workdir / "register" / "scans.yaml";
  }

  for (const auto& backend : spec.backends) {
    std::vector<std::string> args = {"build", scans.string(), "-o", out(), "--backend", backend,
                                     "--resolution", fmt::format("{}", spec.grid.resolution)};
    if (spec.grid.max_range > 0.0) append(args, {"--max-range", fmt::format("{}", spec.grid.max_range)});
    // the registered scans.yaml points at the scan files beside the original one
    stages.push_back({"build-" + backend, "build", {{args, ""}}, {scans.parent_path(), scans_dir}, {}});
    const fs::path map = workdir / ("build-" + backend);

    std::vector<std::string> floor_args = {"floor", out()};
    append(floor_args, spec.floor_args);
    stages.push_back({"floor-" + backend, "floor", {{floor_args, ""}}, {map}, map});

    StagePlan mesh{"mesh-" + backend, "mesh", {}, {map}, {}};
    for (const auto& style : spec.mesh_styles)
      mesh.commands.push_back(
          {{"mesh", map.string(), "-o", out(fmt::format("map_{}.{}", style, spec.mesh_format)), "--style", style}, ""});
    stages.push_back(std::move(mesh));
  }

  if (robot.empty() || (spec.localize.empty() && !spec.sweep)) return stages;
  const fs::path map = workdir / ("floor-" + spec.backends.front());
  std::vector<std::pair<std::string, fs::path>> runs;  // non-global runs: name -> localize folder
  std::vector<std::pair<std::string, fs::path>> trajectories;
  for (const auto& run : spec.localize) {
    std::vector<std::string> args = {"localize", map.string(), robot.string(), "--sensor", localize::sensor_kind_name(run.sensor)};
    // left unset, the count is not passed: `texgrid localize` then keeps its KLD bounds
    if (const auto& n = run.config.filter.particles.initial) append(args, {"--particles", std::to_string(*n)});
    append(args, {"--seed", std::to_string(run.seed), "-o", out()});
    if (run.config.global) args.push_back("--global");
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
