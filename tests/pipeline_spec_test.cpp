// The pipeline file: the sample pipelines parse, errors name the file, the line and the field,
// the library's defaults, and the plans of sweeps, registration tasks and a building's storeys.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "cli/runner/executor_dag.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_plan.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using namespace texgrid;
using namespace texgrid::pipeline;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST(PipelineSpec, SamplePipelinesParse) {
  for (const char* name : {"lab", "hallway", "my_scans", "room"}) {
    auto spec = read_pipeline_spec(fs::path(TEXGRID_SAMPLE_DATA) / "pipelines" / (std::string(name) + ".yaml"));
    ASSERT_TRUE(spec.ok()) << spec.error().message;
  }
  auto lab = read_pipeline_spec(fs::path(TEXGRID_SAMPLE_DATA) / "pipelines" / "lab.yaml");
  ASSERT_TRUE(lab->simulate.has_value());
  EXPECT_EQ(lab->backends.size(), 2u);
  EXPECT_EQ(lab->localize.size(), 3u);
  const auto stages = plan_pipeline(*lab, "/tmp/w");
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.front().name, "simulate");
  EXPECT_EQ(stages.back().name, "eval");
  // the demo's commands, exactly as the runner always typed them
  const auto laser = std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s.name == "localize-laser"; });
  ASSERT_NE(laser, stages.end());
  const std::vector<std::string> expected = {"localize", "/tmp/w/floor-openvdb", "/tmp/w/simulate/robot", "--sensor", "laser",
                                             "--particles", "100", "--seed", "1", "-o", "{OUT}"};
  EXPECT_EQ(laser->commands.at(0).args, expected);
  const auto build = std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s.name == "build-octomap"; });
  ASSERT_NE(build, stages.end());
  const std::vector<std::string> build_args = {"build", "/tmp/w/register/scans.yaml", "-o", "{OUT}", "--backend", "octomap",
                                               "--resolution", "0.05"};
  EXPECT_EQ(build->commands.at(0).args, build_args);
  // the real-data pipeline: its own scans, no robot, so no localization
  auto room = read_pipeline_spec(fs::path(TEXGRID_SAMPLE_DATA) / "pipelines" / "room.yaml");
  ASSERT_TRUE(room.ok()) << room.error().message;
  EXPECT_FALSE(room->simulate.has_value());
  EXPECT_TRUE(fs::is_regular_file(room->scans));
  EXPECT_TRUE(room->localize.empty());
}

TEST(PipelineSpec, ErrorsNameFileLineAndField) {
  const TempDir dir("runner_spec");
  write(dir / "p.yaml", "name: x\ninputs:\n  scans: s.yaml\nlocalize:\n  - {sensor: sonar}\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_FALSE(spec.ok());
  EXPECT_NE(spec.error().message.find("p.yaml: line 5"), std::string::npos) << spec.error().message;
  EXPECT_NE(spec.error().message.find("sonar"), std::string::npos);
  write(dir / "q.yaml", "name: [unclosed\n");
  EXPECT_FALSE(read_pipeline_spec(dir / "q.yaml").ok());
  write(dir / "r.yaml", "name: x\n");
  auto r = read_pipeline_spec(dir / "r.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("simulate"), std::string::npos);
  EXPECT_FALSE(read_pipeline_spec(dir / "missing.yaml").ok());
}

TEST(PipelineSpec, SweepPlansEverySeedAndCountThenTheDisagreement) {
  const TempDir dir("runner_sweep");
  write(dir / "p.yaml",
        "name: x\ninputs: {scans: s.yaml, robot: robot}\nlocalize:\n  - {sensor: laser}\n  - {sensor: camera}\n"
        "sweep: {sensors: [camera], reference: laser, particles: [12, 50], seeds: 3}\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  ASSERT_TRUE(spec->sweep.has_value());
  const auto stages = plan_pipeline(*spec, dir / "w");
  const auto sweep = std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s.kind == "sweep"; });
  ASSERT_NE(sweep, stages.end());
  // 2 sensors x 2 counts x 3 seeds localize runs, then one disagreement over all of them
  ASSERT_EQ(sweep->commands.size(), 2u * 2u * 3u + 1u);
  const auto& last = sweep->commands.back();
  EXPECT_EQ(last.args.front(), "disagreement");
  EXPECT_EQ(std::count_if(last.args.begin(), last.args.end(), [](const auto& a) { return a.find("_p") != std::string::npos; }), 12);
  EXPECT_EQ(last.stdout_file, "disagreement.json");
  // eval draws every sensor over the map and the camera's disagreement with the laser
  const auto& eval = stages.back();
  ASSERT_EQ(eval.name, "eval");
  int plots = 0;
  for (const auto& c : eval.commands) plots += c.args.front() == "plot";
  EXPECT_EQ(plots, 1) << "no ground truth: only the camera-vs-laser disagreement plot";
}

TEST(PipelineSpec, BadSweepNamesTheLine) {
  const TempDir dir("runner_bad_sweep");
  write(dir / "p.yaml", "name: x\ninputs: {scans: s.yaml}\nsweep:\n  sensors: [laser]\n  reference: laser\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_FALSE(spec.ok());
  EXPECT_NE(spec.error().message.find("p.yaml: line 4"), std::string::npos) << spec.error().message;
  write(dir / "q.yaml", "name: x\ninputs: {scans: s.yaml}\nsweep: {particles: [0]}\n");
  EXPECT_FALSE(read_pipeline_spec(dir / "q.yaml").ok());
  write(dir / "r.yaml", "name: x\ninputs: {scans: s.yaml}\nsweep: {seeds: many}\n");
  auto r = read_pipeline_spec(dir / "r.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("seeds"), std::string::npos) << r.error().message;
}

TEST(PipelineSpec, DefaultsAreTheLibrarysOwn) {
  const TempDir dir("runner_defaults");
  write(dir / "p.yaml", "name: x\ninputs: {scans: s.yaml, robot: robot}\nbuild: {backends: [openvdb]}\n"
                        "localize:\n  - {sensor: laser}\n  - {sensor: camera, particles: 300, global: true}\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->grid.resolution, GridConfig{}.resolution);
  EXPECT_EQ(spec->grid.max_range, GridConfig{}.max_range);
  ASSERT_EQ(spec->localize.size(), 2u);
  EXPECT_FALSE(spec->localize[0].config.filter.particles.initial.has_value());
  EXPECT_EQ(spec->localize[0].config.filter.particles.initial_count(), localize::ParticleCount::kDefaultInitial);
  EXPECT_EQ(spec->localize[1].config.filter.particles.initial_count(), 300u);
  EXPECT_TRUE(spec->localize[1].config.global);
  EXPECT_EQ(spec->localize[1].name, "camera-global");
  const auto stages = plan_pipeline(*spec, dir / "w");
  auto args_of = [&](const std::string& name) {
    const auto it = std::find_if(stages.begin(), stages.end(), [&](const auto& s) { return s.name == name; });
    return it == stages.end() ? std::vector<std::string>{} : it->commands.at(0).args;
  };
  auto has = [](const std::vector<std::string>& args, const std::string& a) {
    return std::find(args.begin(), args.end(), a) != args.end();
  };
  // a count left at the default is not passed, so `texgrid localize` runs exactly as typed by hand
  EXPECT_FALSE(has(args_of("localize-laser"), "--particles"));
  EXPECT_TRUE(has(args_of("localize-camera-global"), "300"));
  EXPECT_TRUE(has(args_of("localize-camera-global"), "--global"));
  EXPECT_FALSE(has(args_of("build-openvdb"), "--max-range")) << "no limit by default";
}

TEST(PipelineSpec, BadStageValuesNameTheLine) {
  const TempDir dir("runner_bad_values");
  write(dir / "p.yaml", "name: x\ninputs: {scans: s.yaml}\nlocalize:\n  - {sensor: laser, particles: 0}\n");
  auto p = read_pipeline_spec(dir / "p.yaml");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("p.yaml: line 4"), std::string::npos) << p.error().message;
  write(dir / "q.yaml", "name: x\ninputs: {scans: s.yaml}\nbuild:\n  max_range: -1\n");
  auto q = read_pipeline_spec(dir / "q.yaml");
  ASSERT_FALSE(q.ok());
  EXPECT_NE(q.error().message.find("q.yaml: line 4"), std::string::npos) << q.error().message;
  write(dir / "r.yaml", "name: x\ninputs: {scans: s.yaml}\nbuild:\n  resolution: fine\n");
  auto r = read_pipeline_spec(dir / "r.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("r.yaml: line 4"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("resolution"), std::string::npos) << r.error().message;
}

// register: {tasks: 2}: a map stage (--grow), then the register stage's two pair tasks, free to run
// at the same time, and the solve that waits for both; without `tasks` one register command.
TEST(PipelineSpec, RegisterTasksPlanTheMapThePairSharesAndTheSolve) {
  const TempDir dir("runner_register_tasks");
  write(dir / "p.yaml", "name: r\ninputs: {scans: s.yaml}\nregister: {voxel: 0.1, level: auto, tasks: 2}\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  const fs::path work = fs::absolute(dir / "w");
  const auto stages = plan_pipeline(*spec, work);
  ASSERT_GE(stages.size(), 2u);
  ASSERT_EQ(stages[0].name, "register-map");
  const auto& grow = stages[0].commands.at(0).args;
  EXPECT_NE(std::find(grow.begin(), grow.end(), "--grow"), grow.end());
  EXPECT_EQ(std::find(grow.begin(), grow.end(), "--level"), grow.end()) << "levelling belongs to the solve";
  ASSERT_EQ(stages[1].name, "register");
  ASSERT_EQ(stages[1].commands.size(), 3u);
  const std::string grown = (work / "register-map" / "grown.json").string();
  for (int t = 0; t < 2; ++t) {
    const auto& args = stages[1].commands[t].args;
    const auto at = std::find(args.begin(), args.end(), "--pairs");
    ASSERT_NE(at, args.end());
    EXPECT_EQ(*(at + 1), std::to_string(t + 1) + "/2");
    EXPECT_NE(std::find(args.begin(), args.end(), grown), args.end());
  }
  const auto& solve = stages[1].commands[2].args;
  EXPECT_NE(std::find(solve.begin(), solve.end(), "--solve"), solve.end());
  EXPECT_NE(std::find(solve.begin(), solve.end(), "--level"), solve.end());
  const auto deps = task_dependencies(stages[1]);
  EXPECT_TRUE(deps[0].empty() && deps[1].empty()) << "the pair tasks are independent";
  EXPECT_EQ(deps[2], (std::vector<std::size_t>{0, 1})) << "the solve waits for both";
  EXPECT_EQ(task_levels(deps), (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(stage_dependencies(stages, work)[1], (std::vector<std::size_t>{0}));

  write(dir / "bad.yaml", "name: r\ninputs: {scans: s.yaml}\nregister: {tasks: -1}\n");
  EXPECT_FALSE(read_pipeline_spec(dir / "bad.yaml").ok());
  write(dir / "one.yaml", "name: r\ninputs: {scans: s.yaml}\nregister: {voxel: 0.1}\n");
  auto one = read_pipeline_spec(dir / "one.yaml");
  ASSERT_TRUE(one.ok()) << one.error().message;
  const auto single = plan_pipeline(*one, work);
  EXPECT_EQ(single.at(0).name, "register");
  EXPECT_EQ(single.at(0).commands.size(), 1u);
}

// A building: the simulator writes one robot log per storey (robot/storey_K), so every localize
// stage runs one independent task per storey, each on its storey's map (--storey K), and eval
// scores each storey's run against that storey's ground truth.
TEST(PipelineSpec, BuildingLocalizesEveryStoreyAsItsOwnTask) {
  const TempDir dir("runner_building");
  write(dir / "p.yaml", "name: b\nsimulate: {world: " + std::string(TEXGRID_SAMPLE_DATA) +
                            "/worlds/building.yaml, preset: small}\nregister: false\n"
                            "localize:\n  - {sensor: laser}\n  - {sensor: camera}\n"
                            "sweep: {sensors: [camera], reference: laser, particles: [12], seeds: 1}\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  ASSERT_EQ(spec->simulate->storeys, 3u);
  const fs::path work = fs::absolute(dir / "w");
  const auto stages = plan_pipeline(*spec, work);
  const auto stage = [&](const std::string& name) {
    return std::find_if(stages.begin(), stages.end(), [&](const auto& s) { return s.name == name; });
  };
  // without registration the map is built on the simulator's true poses, not its perturbed guesses
  const auto build = stage("build-openvdb");
  ASSERT_NE(build, stages.end());
  const auto& build_args = build->commands.at(0).args;
  EXPECT_NE(std::find(build_args.begin(), build_args.end(), (work / "simulate" / "scans_groundtruth.yaml").string()),
            build_args.end());
  EXPECT_EQ(std::find(build_args.begin(), build_args.end(), (work / "simulate" / "scans.yaml").string()), build_args.end());
  const auto laser = stage("localize-laser");
  ASSERT_NE(laser, stages.end());
  ASSERT_EQ(laser->commands.size(), 6u);  // a run per storey, then calibrate-motion on each (the camera's motion)
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& args = laser->commands[k].args;
    const auto has = [&](const std::string& a, const std::string& b) {
      const auto at = std::find(args.begin(), args.end(), a);
      return at != args.end() && at + 1 != args.end() && *(at + 1) == b;
    };
    EXPECT_EQ(args.at(2), (work / "simulate" / "robot" / ("storey_" + std::to_string(k))).string());
    EXPECT_TRUE(has("--storey", std::to_string(k))) << k;
    EXPECT_TRUE(has("-o", "{OUT}/storey_" + std::to_string(k))) << k;
  }
  const auto laser_deps = task_dependencies(*laser);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(laser_deps[k].empty()) << "the storeys' runs are independent";
    EXPECT_EQ(laser_deps[3 + k], std::vector<std::size_t>{k}) << "storey " << k << "'s calibration waits for its run";
  }

  // the sweep: every storey's runs and its own disagreement
  const auto sweep = stage("sweep");
  ASSERT_NE(sweep, stages.end());
  ASSERT_EQ(sweep->commands.size(), 3u * (2u + 1u));
  EXPECT_EQ(sweep->commands[2].stdout_file, "disagreement_storey_0.json");
  EXPECT_EQ(sweep->commands[8].stdout_file, "disagreement_storey_2.json");

  const auto eval = stage("eval");
  ASSERT_NE(eval, stages.end());
  std::vector<std::string> files;
  for (const auto& c : eval->commands) files.push_back(c.stdout_file);
  for (const char* f : {"laser_storey_0_vs_truth.json", "camera_storey_2_vs_truth.json", "camera_storey_1_vs_laser.json"})
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  const auto truth = std::find(eval->commands.front().args.begin(), eval->commands.front().args.end(),
                               (work / "simulate" / "robot" / "storey_0" / "groundtruth.tum").string());
  EXPECT_NE(truth, eval->commands.front().args.end()) << "storey 0's run against storey 0's ground truth";
  const auto plot = std::find_if(eval->commands.begin(), eval->commands.end(),
                                 [](const auto& c) { return c.args.front() == "plot" && c.args.at(1) == "--map"; });
  ASSERT_NE(plot, eval->commands.end());
  EXPECT_EQ(plot->args.at(2), (work / "floor-openvdb" / "storey_0").string()) << "drawn over the storey's own map";

  // a recorded robot folder with storey_K logs is planned the same way
  fs::create_directories(dir / "robot" / "storey_0");
  fs::create_directories(dir / "robot" / "storey_1");
  write(dir / "q.yaml", "name: q\ninputs: {scans: s.yaml, robot: robot}\nlocalize:\n  - {sensor: laser}\n");
  auto recorded = read_pipeline_spec(dir / "q.yaml");
  ASSERT_TRUE(recorded.ok()) << recorded.error().message;
  const auto q = plan_pipeline(*recorded, work);
  const auto q_laser = std::find_if(q.begin(), q.end(), [](const auto& s) { return s.name == "localize-laser"; });
  ASSERT_NE(q_laser, q.end());
  EXPECT_EQ(q_laser->commands.size(), 2u);
}
