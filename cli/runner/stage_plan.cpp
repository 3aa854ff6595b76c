#include "cli/runner/stage_plan.hpp"

#include <fmt/format.h>

#include <optional>

#include "cli/runner/stage_args.hpp"
#include "formats/motion_yaml.hpp"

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


/// One robot log to localize: the whole log, or storey K's of a building (its folder robot/storey_K,
/// its map picked with --storey K, its outputs under storey_K/ of each stage).
struct RobotLog {
  fs::path folder;
  std::optional<std::size_t> storey;
  fs::path groundtruth;  ///< empty when there is none
  /// Subfolder of a stage for this log's runs ("" for the whole log).
  std::string subfolder() const { return storey ? fmt::format("storey_{}", *storey) : ""; }
  /// Appended to the names of this log's files in a shared folder ("" for the whole log).
  std::string tag() const { return storey ? "_" + subfolder() : ""; }
};

/// Camera and floor-boundary tracking runs read the laser run's calibration (`--motion-file`).
bool uses_calibrated_motion(localize::SensorKind sensor, bool global) {
  return !global && sensor != localize::SensorKind::laser;
}

/// The run whose trajectory calibrates the motion model of the other sensors' tracking runs: the
/// first laser run that tracks (its poses are the reference `calibrate-motion` fits the
/// odometry's spreads to). Null when the pipeline has none or no run would read the calibration.
const LocalizeSpec* motion_reference_run(const PipelineSpec& spec) {
  bool wanted = false;
  for (const auto& run : spec.localize) wanted = wanted || uses_calibrated_motion(run.sensor, run.config.global);
  if (spec.sweep)
    for (const auto kind : spec.sweep->sensors) wanted = wanted || uses_calibrated_motion(kind, spec.sweep->config.global);
  if (!wanted) return nullptr;
  for (const auto& run : spec.localize)
    if (run.sensor == localize::SensorKind::laser && !run.config.global) return &run;
  return nullptr;
}

/// The logs under `robot`: one per storey (robot/storey_K, K < storeys) or the folder itself.
std::vector<RobotLog> robot_logs(const fs::path& robot, std::size_t storeys, bool simulated) {
  std::vector<fs::path> folders;
  for (std::size_t k = 0; k < storeys; ++k) folders.push_back(robot / fmt::format("storey_{}", k));
  if (storeys == 0) folders.push_back(robot);
  std::vector<RobotLog> logs;
  for (std::size_t k = 0; k < folders.size(); ++k) {
    const fs::path truth = folders[k] / "groundtruth.tum";
    std::error_code ec;
    logs.push_back({folders[k], storeys == 0 ? std::nullopt : std::optional(k),
                    simulated || fs::exists(truth, ec) ? truth : fs::path()});
  }
  return logs;
}

/// Storey logs of a recorded robot folder: robot/storey_0, storey_1, ... (0 when it has none).
std::size_t recorded_storeys(const fs::path& robot) {
  std::size_t k = 0;
  std::error_code ec;
  while (fs::is_directory(robot / fmt::format("storey_{}", k), ec)) ++k;
  return k;
}

/// The seed paper's Fig. 3: every (sensor, particle count, seed) localized into a subfolder, then
/// `texgrid disagreement` over all of them; a building's storeys each get the whole sweep. With a
/// `calibration` folder (the laser run's) the camera and floor-boundary runs read its motion.yaml.
StagePlan plan_sweep(const SweepSpec& sweep, const fs::path& map, const fs::path& robot, const std::vector<RobotLog>& logs,
                     const fs::path& calibration) {
  StagePlan stage{"sweep", "sweep", {}, {map, robot}, {}};
  std::vector<localize::SensorKind> sensors = sweep.sensors;
  sensors.push_back(sweep.reference);
  std::string joined;
  for (const auto s : sweep.sensors) joined += (joined.empty() ? "" : ",") + std::string(localize::sensor_kind_name(s));
  for (const auto& log : logs) {
    const std::string prefix = log.storey ? log.subfolder() + "/" : "";
    std::vector<std::string> disagreement = {"disagreement"};
    if (!calibration.empty()) stage.inputs.push_back(calibration / log.subfolder() / formats::kMotionYaml);
    for (const auto kind : sensors)
      for (const int n : sweep.particles)
        for (int seed = 1; seed <= sweep.seeds; ++seed) {
          const std::string run = out(fmt::format("{}{}_p{}_s{}", prefix, localize::sensor_kind_name(kind), n, seed));
          localize::LocalizerConfig config = sweep.config;
          config.filter.particles.initial = static_cast<std::size_t>(n);
          auto args = localize_args({map, log.folder, run, kind, static_cast<std::uint64_t>(seed), false, &config,
                                     &sweep.models, log.storey});
          if (!calibration.empty() && uses_calibrated_motion(kind, config.global))
            append(args, {"--motion-file", (calibration / log.subfolder() / formats::kMotionYaml).string()});
          append(args, sweep.args);
          stage.commands.push_back({args, ""});
          disagreement.push_back(run);
        }
    append(disagreement, {"--sensor", joined, "--reference", localize::sensor_kind_name(sweep.reference), "-o",
                          out("disagreement" + log.tag() + ".png"), "--json"});
    stage.commands.push_back({disagreement, "disagreement" + log.tag() + ".json"});
  }
  return stage;
}

/// Every run of one robot log against its ground truth (and camera / floorline against laser, the
/// Fig. 3 measure), plus one picture of every sensor over the map and their errors over time.
/// `tag` goes into the file names (a building's storey), `map` is that log's floor map.
void plan_eval(StagePlan& eval, const std::vector<std::pair<std::string, fs::path>>& trajectories,
               const std::vector<std::pair<std::string, fs::path>>& runs, const fs::path& map,
               const fs::path& groundtruth, const std::string& tag) {
  for (const auto& [name, tum] : trajectories) {
    eval.inputs.push_back(tum);
    if (!groundtruth.empty())
      eval.commands.push_back({{"eval", tum.string(), groundtruth.string(), "--json"}, name + tag + "_vs_truth.json"});
  }
  if (!groundtruth.empty()) eval.inputs.push_back(groundtruth);
  const fs::path laser = laser_tum(trajectories);
  const bool has_laser = !laser.empty();
  for (const auto& [name, tum] : trajectories)
    if (has_laser && (name == "camera" || name == "floorline"))
      eval.commands.push_back({{"eval", tum.string(), laser.string(), "--json"},
                               name + tag + "_vs_laser.json"});
  if (runs.empty()) return;
  std::vector<std::string> paths = {"--path", "dead_reckoning=" + (runs.front().second / "dead_reckoning.tum").string()};
  for (const auto& [name, folder] : runs) append(paths, {"--path", name + "=" + (folder / "trajectory_best.tum").string()});
  if (!groundtruth.empty()) {
    std::vector<std::string> args = {"plot", "--map", map.string(), "--truth", groundtruth.string(),
                                     "-o", out("all_sensors" + tag + ".png"), "--errors", out("errors_vs_truth" + tag + ".png")};
    append(args, paths);
    eval.commands.push_back({args, ""});
  }
  if (has_laser && runs.size() > 1) {
    std::vector<std::string> args = {"plot", "--reference", "laser", "--errors", out("disagreement_vs_laser" + tag + ".png")};
    append(args, std::vector<std::string>(paths.begin() + 2, paths.end()));
    eval.commands.push_back({args, ""});
  }
}

}  // namespace

std::vector<StagePlan> plan_pipeline(const PipelineSpec& spec, const fs::path& workdir_in) {
  const fs::path workdir = fs::absolute(workdir_in);
  std::vector<StagePlan> stages;
  fs::path scans = spec.scans;
  fs::path robot = spec.robot;

  if (spec.simulate) {
    const auto& sim = *spec.simulate;
    stages.push_back({"simulate", "simulate", {{simulate_args(sim, out()), ""}}, {sim.world}, {}});
    // scans.yaml holds the perturbed guesses registration starts from; without registration the
    // map is built on the simulator's true poses (the guesses are off by up to 0.3 m, 5 deg, 1 deg tilt)
    scans = workdir / "simulate" / (spec.register_scans ? "scans.yaml" : "scans_groundtruth.yaml");
    robot = workdir / "simulate" / "robot";
  } else if (!spec.rgbd.empty()) {
    stages.push_back({"ingest", "ingest", {{{"ingest", "rgbd", spec.rgbd.string(), "-o", out("scans.yaml")}, ""}},
                      {spec.rgbd}, {}});
    scans = workdir / "ingest" / "scans.yaml";
  }
  const fs::path scans_dir = scans.parent_path();

  if (spec.register_scans) {
    StagePlan reg{"register", "register", {}, {scans_dir}, {}};
    cli::RegisterOptions options = spec.registration;
    options.scans = scans.string();
    const auto typed = [&](const cli::RegisterOptions& o) {
      auto args = register_args(o);
      // raw `args` of older files go before --level, where the runner always typed them
      const auto at = o.level ? args.end() - 1 : args.end();
      args.insert(at, spec.register_args.begin(), spec.register_args.end());
      return StageCommand{args, ""};
    };
    if (spec.register_tasks > 0) {
      // the map grows in one task; the pose graph's pairs align in independent tasks; one solves it
      cli::RegisterOptions task = options;
      task.level = task.strict = false;
      task.grow = true;
      task.out = out("grown.json");
      stages.push_back({"register-map", "register", {typed(task)}, {scans_dir}, {}});
      task.grow = false;
      task.grown = (workdir / "register-map" / "grown.json").string();
      reg.inputs.push_back(workdir / "register-map");
      for (int t = 1; t <= spec.register_tasks; ++t) {
        task.pairs = fmt::format("{}/{}", t, spec.register_tasks);
        task.out = out(fmt::format("pairs_{}.json", t));
        reg.commands.push_back(typed(task));
        options.solve.push_back(task.out);
      }
      options.grown = task.grown;
    }
    options.out = out("scans.yaml");
    reg.commands.push_back(typed(options));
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
  const std::size_t storeys = spec.simulate ? spec.simulate->storeys : recorded_storeys(robot);
  const std::vector<RobotLog> logs = robot_logs(robot, storeys, spec.simulate.has_value());
  // The laser run's trajectory calibrates the motion model (`calibrate-motion --reference`); the
  // camera and floor-boundary tracking runs read that motion.yaml. The reference is the weighted
  // mean, not the best lineage: the lineage jumps at resamplings by more than the odometry errs
  // over an update (docs/experiments.md, "The camera's motion from the laser run").
  const LocalizeSpec* laser = motion_reference_run(spec);
  const fs::path calibration = laser ? workdir / ("localize-" + laser->name) : fs::path();
  for (const auto& run : spec.localize) {
    StagePlan stage{"localize-" + run.name, "localize", {}, {map, robot}, {}};
    const bool calibrated = laser && uses_calibrated_motion(run.sensor, run.config.global);
    for (const auto& log : logs) {
      auto args = localize_args({map, log.folder, out(log.subfolder()), run.sensor, run.seed, true, &run.config,
                                 &run.models, log.storey});
      const fs::path motion = calibration / log.subfolder() / formats::kMotionYaml;
      if (calibrated) {
        append(args, {"--motion-file", motion.string()});
        stage.inputs.push_back(motion);
      }
      append(args, run.args);
      stage.commands.push_back({args, ""});
    }
    for (const auto& log : logs) {  // each after its log's run (the {OUT} paths nest)
      if (&run != laser) break;
      const std::string folder = out(log.subfolder());
      stage.commands.push_back({{"calibrate-motion", log.folder.string(), "--reference", folder + "/trajectory_mean.tum",
                                 "-o", folder + "/" + formats::kMotionYaml},
                                ""});
    }
    stages.push_back(std::move(stage));
  }
  if (spec.sweep) stages.push_back(plan_sweep(*spec.sweep, map, robot, logs, calibration));
  if (!spec.eval) return stages;
  StagePlan eval{"eval", "eval", {}, {}, {}};
  for (const auto& log : logs) {
    std::vector<std::pair<std::string, fs::path>> runs;  // non-global runs: name -> localize folder
    std::vector<std::pair<std::string, fs::path>> trajectories;
    for (const auto& run : spec.localize) {
      const fs::path folder = workdir / ("localize-" + run.name) / log.subfolder();
      trajectories.emplace_back(run.name, folder / "trajectory_best.tum");
      if (!run.config.global) runs.emplace_back(run.name, folder);
    }
    plan_eval(eval, trajectories, runs, log.storey ? map / log.subfolder() : map, log.groundtruth, log.tag());
  }
  if (!eval.commands.empty()) stages.push_back(std::move(eval));
  return stages;
}

}  // namespace texgrid::pipeline
