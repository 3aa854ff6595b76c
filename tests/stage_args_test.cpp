// The pipeline file's stage blocks are read into the subcommands' own options and typed back into
// argv: that argv parsed by the subcommand's own option parser gives the same config; the sample
// pipelines plan the commands they always did; unknown fields name the file, line and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli/floor_options.hpp"
#include "cli/localize_options.hpp"
#include "cli/register_options.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_args.hpp"
#include "cli/runner/stage_plan.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace texgrid;
using namespace texgrid::pipeline;
using texgrid::testing::TempDir;

namespace {

/// Parses `args` (args[0] the subcommand) with an option adder, as the subcommand's program does.
template <class Options, class Adder>
Options parse_with(const std::vector<std::string>& args, Adder add, CLI::App& app) {
  Options o;
  auto* sub = app.add_subcommand(args.at(0));
  add(*sub, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  app.parse(reversed);
  return o;
}

Result<PipelineSpec> spec_of(const TempDir& dir, const std::string& text) {
  std::ofstream(dir / "p.yaml") << "name: x\ninputs: {scans: s.yaml, robot: robot}\n" << text;
  return read_pipeline_spec(dir / "p.yaml");
}

const StagePlan& stage_named(const std::vector<StagePlan>& stages, const std::string& name) {
  const auto it = std::find_if(stages.begin(), stages.end(), [&](const auto& s) { return s.name == name; });
  if (it == stages.end()) throw std::runtime_error("no stage " + name);
  return *it;
}

/// What `texgrid floor MAPDIR` makes its maps with (FloorConfig's CLI-set fields, storey, band).
void expect_same_floor(const cli::FloorOptions& a, const cli::FloorOptions& b) {
  EXPECT_EQ(a.map_dir, b.map_dir);
  EXPECT_EQ(a.floor.z_min, b.floor.z_min);
  EXPECT_EQ(a.floor.z_max, b.floor.z_max);
  EXPECT_EQ(a.floor.floor_z, b.floor.floor_z);
  EXPECT_EQ(a.floor.resolution, b.floor.resolution);
  EXPECT_EQ(a.floor.slice_z, b.floor.slice_z);
  EXPECT_EQ(a.floor.local_floor.max_rise_m, b.floor.local_floor.max_rise_m);
  EXPECT_EQ(a.floor.spill_sigmas, b.floor.spill_sigmas);
  EXPECT_EQ(a.floor.close_gap_m, b.floor.close_gap_m);
  EXPECT_EQ(a.floor.fill_free_gap_m, b.floor.fill_free_gap_m);
  EXPECT_EQ(a.storey, b.storey);
  EXPECT_EQ(a.band_by_hand, b.band_by_hand);
}

void expect_same_localize(const LocalizeSpec& run, const cli::LocalizeOptions& o) {
  const auto& a = run.config;
  const auto& b = o.config;
  EXPECT_EQ(run.sensor, o.sensor.kind);
  EXPECT_EQ(run.seed, o.seed);
  EXPECT_EQ(a.filter.particles.initial, b.filter.particles.initial);
  EXPECT_EQ(a.filter.particles.min, b.filter.particles.min);
  EXPECT_EQ(a.filter.particles.max, b.filter.particles.max);
  EXPECT_EQ(a.filter.kld.enabled, b.filter.kld.enabled);
  EXPECT_EQ(a.filter.recovery.enabled, b.filter.recovery.enabled);
  EXPECT_EQ(a.filter.threads, b.filter.threads);
  EXPECT_EQ(a.global, b.global);
  EXPECT_EQ(a.global_candidates, b.global_candidates);
  EXPECT_EQ(a.update_min_translation, b.update_min_translation);
  EXPECT_EQ(a.update_min_rotation, b.update_min_rotation);
  EXPECT_EQ(a.max_scans, b.max_scans);
  const auto& m = run.models;
  const auto& n = o.sensor;
  EXPECT_EQ(m.laser_model, n.laser_model);
  EXPECT_EQ(m.laser.beams, n.laser.beams);
  EXPECT_EQ(m.laser.max_range, n.laser.max_range);
  EXPECT_EQ(m.camera.score.target_ess_fraction, n.camera.score.target_ess_fraction);
  EXPECT_EQ(m.floorline.likelihood_scale, n.floorline.likelihood_scale);
  EXPECT_EQ(m.floorline.z_rand, n.floorline.z_rand);
}

std::string plan_text(const std::vector<StagePlan>& stages) {
  std::ostringstream text;
  for (const auto& s : stages) {
    text << "stage " << s.name << " (" << s.kind << ")\n";
    for (const auto& c : s.commands) {
      text << " ";
      for (const auto& a : c.args) text << " " << a;
      if (!c.stdout_file.empty()) text << " > " << c.stdout_file;
      text << "\n";
    }
  }
  return text.str();
}

}  // namespace

TEST(StageArgs, RegisterOptionsRoundTripThroughTheRegisterParser) {
  const TempDir dir("stage_args_register");
  auto spec = spec_of(dir, "register: {method: ndt, level: auto, voxel: 0.1, graph_partners: 3, source_points: 2000,"
                           " allow_partial: true, upright: true, strict: true}\n");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  cli::RegisterOptions expected = spec->registration;
  EXPECT_NE(expected, cli::RegisterOptions{}) << "the file's values must reach the options";
  expected.scans = "/s.yaml";
  expected.out = "/o/scans.yaml";
  CLI::App app;
  const auto parsed = parse_with<cli::RegisterOptions>(register_args(expected), cli::add_register_options, app);
  EXPECT_EQ(parsed, expected);
  // defaults: nothing but the files and the method is typed
  cli::RegisterOptions plain;
  plain.scans = "/s.yaml", plain.out = "/o.yaml";
  EXPECT_EQ(register_args(plain), (std::vector<std::string>{"register", "/s.yaml", "-o", "/o.yaml", "--method", "gicp"}));
}

TEST(StageArgs, FloorOptionsRoundTripThroughTheFloorParser) {
  const TempDir dir("stage_args_floor");
  for (const std::string block : {"floor: {z_min: 0.1, z_max: 0.8, resolution: 0.1, slice_z: 1.2, close_gap: 0,"
                                  " fill_gap: 0.3, spill_sigmas: -1, local_floor_rise: 0.2, storey: 1}\n",
                                  "floor: {floor_z: -0.25}\n", "floor: {floor_z: auto}\n", "floor: {}\n"}) {
    auto spec = spec_of(dir, block);
    ASSERT_TRUE(spec.ok()) << spec.error().message;
    cli::FloorOptions expected = spec->floor;
    expected.map_dir = "/map";
    CLI::App app;
    auto parsed = parse_with<cli::FloorOptions>(floor_args(expected), cli::add_floor_options, app);
    ASSERT_TRUE(cli::finish_floor_options(*app.get_subcommand("floor"), parsed).ok());
    SCOPED_TRACE(block);
    expect_same_floor(parsed, expected);
  }
}

TEST(StageArgs, LocalizeOptionsRoundTripThroughTheLocalizeParser) {
  const TempDir dir("stage_args_localize");
  auto spec = spec_of(dir, "localize:\n"
                           "  - {sensor: floorline, particles: 300, min_particles: 200, max_particles: 900, seed: 4, kld: false,"
                           " recovery: false, global: true, global_candidates: 7, update_min_d: 0.1, update_min_a: 0.25,"
                           " max_scans: 50, threads: 2, model: beam, beams: 90, max_range: 12.5, camera_ess: 0.3,"
                           " floorline_scale: 0.2, floorline_z_rand: 0.05}\n"
                           "  - {sensor: camera}\n");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  for (const auto& run : spec->localize) {
    SCOPED_TRACE(run.name);
    const auto args = localize_args({"/map", "/robot", "/out", run.sensor, run.seed, true, &run.config, &run.models, std::nullopt});
    CLI::App app;
    auto parsed = parse_with<cli::LocalizeOptions>(args, cli::add_localize_options, app);
    ASSERT_TRUE(cli::finish_localize_options(*app.get_subcommand("localize"), parsed).ok());
    expect_same_localize(run, parsed);
  }
  // the default run types only the sensor, the seed and the output
  EXPECT_EQ(localize_args({"/map", "/robot", "/out", localize::SensorKind::camera, 1, true, nullptr, nullptr, std::nullopt}),
            (std::vector<std::string>{"localize", "/map", "/robot", "--sensor", "camera", "--seed", "1", "-o", "/out"}));
}

TEST(StageArgs, SamplePipelinesPlanTheCommandsTheyAlwaysDid) {
  // tests/data/plans/NAME.txt: plan_pipeline's output, first written before the stages were typed.
  // A deliberate change to a sample pipeline rewrites it with TEXGRID_UPDATE_GOLDEN=1 (review the diff).
  const fs::path samples = TEXGRID_SAMPLE_DATA;
  for (const std::string name : {"lab", "hallway", "my_scans", "room"}) {
    SCOPED_TRACE(name);
    auto spec = read_pipeline_spec(samples / "pipelines" / (name + ".yaml"));
    ASSERT_TRUE(spec.ok()) << spec.error().message;
    const fs::path golden = fs::path(TEXGRID_TEST_DATA_DIR) / "plans" / (name + ".txt");
    if (std::getenv("TEXGRID_UPDATE_GOLDEN")) {
      std::string text = plan_text(plan_pipeline(*spec, "/w"));
      for (std::size_t at = 0; (at = text.find(samples.string(), at)) != std::string::npos;)
        text.replace(at, samples.string().size(), "SAMPLE_DATA");
      std::ofstream(golden) << text;
    }
    std::ifstream in(golden);
    ASSERT_TRUE(in) << "missing golden plan";
    std::string expected((std::istreambuf_iterator<char>(in)), {});
    for (std::size_t at = 0; (at = expected.find("SAMPLE_DATA", at)) != std::string::npos;)
      expected.replace(at, 11, samples.string());
    EXPECT_EQ(plan_text(plan_pipeline(*spec, "/w")), expected);
  }
}

TEST(StageArgs, CameraAndFloorlineRunsReadTheMotionCalibratedFromTheLaserRun) {
  const TempDir dir("stage_args_calibration");
  auto spec = spec_of(dir, "localize:\n  - {sensor: camera}\n  - {sensor: laser}\n  - {sensor: floorline}\n"
                           "  - {sensor: camera, global: true}\n");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  const auto stages = plan_pipeline(*spec, "/w");
  const auto& laser = stage_named(stages, "localize-laser").commands;
  ASSERT_EQ(laser.size(), 2u);  // the laser run, then calibrate-motion against its trajectory
  EXPECT_EQ(laser[1].args, (std::vector<std::string>{"calibrate-motion", fs::weakly_canonical(dir / "robot").string(),
                                                     "--reference", "{OUT}/trajectory_mean.tum", "-o", "{OUT}/motion.yaml"}));
  for (const std::string name : {"localize-camera", "localize-floorline"}) {
    const auto& stage = stage_named(stages, name);
    const auto& args = stage.commands.at(0).args;
    const auto at = std::find(args.begin(), args.end(), "--motion-file");
    ASSERT_NE(at, args.end()) << name;
    EXPECT_EQ(*(at + 1), "/w/localize-laser/motion.yaml") << name;
    EXPECT_NE(std::find(stage.inputs.begin(), stage.inputs.end(), fs::path("/w/localize-laser/motion.yaml")), stage.inputs.end());
  }
  const auto& global = stage_named(stages, "localize-camera-global").commands.at(0).args;
  EXPECT_EQ(std::find(global.begin(), global.end(), "--motion-file"), global.end());  // a global start keeps the defaults
  // without a laser run nothing is calibrated
  auto alone = spec_of(dir, "localize:\n  - {sensor: camera}\n");
  ASSERT_TRUE(alone.ok()) << alone.error().message;
  const auto alone_stages = plan_pipeline(*alone, "/w");
  const auto& args = stage_named(alone_stages, "localize-camera").commands.at(0).args;
  EXPECT_EQ(std::find(args.begin(), args.end(), "--motion-file"), args.end());
}

TEST(StageArgs, RawArgsOfOlderFilesStillPassAndMatchTheTypedKeys) {
  const TempDir dir("stage_args_compat");
  auto typed = spec_of(dir, "floor: {z_min: 0.05, z_max: 0.5}\n");
  ASSERT_TRUE(typed.ok()) << typed.error().message;
  const auto typed_floor = stage_named(plan_pipeline(*typed, "/w"), "floor-openvdb").commands.at(0).args;
  auto raw = spec_of(dir, "floor: {args: [--z-min, \"0.05\", --z-max, \"0.5\"]}\n");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  EXPECT_EQ(stage_named(plan_pipeline(*raw, "/w"), "floor-openvdb").commands.at(0).args, typed_floor);
  auto reg = spec_of(dir, "register: {method: icp, args: [--voxel, \"0.1\"], level: auto}\n");
  ASSERT_TRUE(reg.ok()) << reg.error().message;
  EXPECT_EQ(stage_named(plan_pipeline(*reg, "/w"), "register").commands.at(0).args,
            (std::vector<std::string>{"register", fs::weakly_canonical(dir / "s.yaml").string(), "-o", "{OUT}/scans.yaml",
                                      "--method", "icp", "--voxel", "0.1", "--level"}));
}

TEST(StageArgs, UnknownFieldsAndBadValuesNameFileLineAndField) {
  const TempDir dir("stage_args_unknown");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"floor:\n  z_mni: 0.1\n", "z_mni"},
      {"register:\n  method: gicp\n  voxels: 0.1\n", "voxels"},
      {"localize:\n  - {sensor: laser,\n     partciles: 10}\n", "partciles"},
      {"sweep:\n  sensors: [camera]\n  bogus: 1\n", "bogus"},
      {"colour: red\n", "colour"},
      {"register:\n  method: sift\n", "sift"},
      {"floor:\n  floor_z: high\n", "floor_z"},
      {"localize:\n  - {sensor: laser,\n     model: sonar}\n", "sonar"},
      {"sweep:\n  sensors: [camera]\n  model: sonar\n", "model"},
      {"localize:\n  - {sensor: laser,\n     beams: 0}\n", "beams"},
  };
  for (const auto& [text, field] : cases) {
    SCOPED_TRACE(text);
    auto spec = spec_of(dir, text);
    ASSERT_FALSE(spec.ok());
    const std::string& message = spec.error().message;
    EXPECT_NE(message.find("p.yaml: line "), std::string::npos) << message;
    EXPECT_NE(message.find(field), std::string::npos) << message;
    // the field's own line: the block starts on line 3, the field is on its last line
    const int last_line = 2 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    EXPECT_NE(message.find("line " + std::to_string(last_line)), std::string::npos) << message;
  }
}
