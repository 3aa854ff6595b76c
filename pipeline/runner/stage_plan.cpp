#include "pipeline/runner/stage_plan.hpp"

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
    reg.commands.push_back({args, ""});
    stages.push_back(std::move(reg));
    scans = workdir / "register" / "scans.yaml";
  }

  for (const auto& backend : spec.backends) {
    std::vector<std::string> args = {"build", scans.string(), "-o", out(), "--backend", backend,
                                     "--resolution", fmt::format("{}", spec.resolution_m)};
    if (spec.max_range_m) append(args, {"--max-range", fmt::format("{}", *spec.max_range_m)});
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

  if (robot.empty() || spec.localize.empty()) return stages;
  const fs::path map = workdir / ("floor-" + spec.backends.front());
  std::vector<std::pair<std::string, fs::path>> trajectories;
  for (const auto& run : spec.localize) {
    std::vector<std::string> args = {"localize", map.string(), robot.string(), "--sensor", run.sensor,
                                     "--particles", std::to_string(run.particles), "--seed",
                                     std::to_string(run.seed), "-o", out()};
    if (run.global) args.push_back("--global");
    append(args, run.args);
    stages.push_back({"localize-" + run.name, "localize", {{args, ""}}, {map, robot}, {}});
    trajectories.emplace_back(run.name, workdir / ("localize-" + run.name) / "trajectory_best.tum");
  }

  if (!spec.eval) return stages;
  StagePlan eval{"eval", "eval", {}, {}, {}};
  for (const auto& [name, tum] : trajectories) {
    eval.inputs.push_back(tum);
    if (!groundtruth.empty())
      eval.commands.push_back({{"eval", tum.string(), groundtruth.string(), "--json"}, name + "_vs_truth.json"});
  }
  if (!groundtruth.empty()) eval.inputs.push_back(groundtruth);
  // The paper's Fig. 3 measure: camera against laser disagreement.
  for (const auto& [name, tum] : trajectories)
    if (name == "camera" || name == "floorline")
      for (const auto& [ref, ref_tum] : trajectories)
        if (ref == "laser")
          eval.commands.push_back({{"eval", tum.string(), ref_tum.string(), "--json"}, name + "_vs_laser.json"});
  if (!eval.commands.empty()) stages.push_back(std::move(eval));
  return stages;
}

}  // namespace texgrid::pipeline
