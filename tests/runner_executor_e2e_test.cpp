// The executors end to end on the small lab pipeline: the local pool (-j 3) and a real single-node
// Slurm (scripts/slurm_single_node.sh) leave the same artefacts, byte for byte, as the sequential
// run; only the stage records (which hold times) and the work folder's path inside the maps differ.
// A Slurm run stopped by a signal cancels its jobs.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "testing/lab_pipeline.hpp"
#include "testing/slurm_cluster.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::run_shell;
using texgrid::testing::run_texgrid;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;

namespace {

/// A file's content with the work folder's own path (maps name their inputs' paths) as "{WORKDIR}".
std::string content_of(const fs::path& file, const fs::path& work) {
  std::string text = slurp(file);
  const std::string root = work.string();
  for (auto pos = text.find(root); pos != std::string::npos; pos = text.find(root, pos))
    text.replace(pos, root.size(), "{WORKDIR}");
  return text;
}

/// Every artefact of a work folder: relative path -> content. Hidden entries (locks, logs, partial
/// folders) and the stage records are left out.
std::map<std::string, std::string> artefacts(const fs::path& work) {
  std::map<std::string, std::string> files;
  for (auto it = fs::recursive_directory_iterator(work); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(".")) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && name != "stage.json") files[fs::relative(it->path(), work).string()] = content_of(it->path(), work);
  }
  return files;
}

void expect_same_artefacts(const fs::path& expected, const fs::path& actual) {
  const auto a = artefacts(expected), b = artefacts(actual);
  ASSERT_GT(a.size(), 10u) << "the sequential run left too little to compare";
  for (const auto& [path, content] : a) {
    const auto it = b.find(path);
    if (it == b.end()) {
      ADD_FAILURE() << path << " missing in " << actual;
      continue;
    }
    EXPECT_TRUE(it->second == content) << path << " differs from the sequential run's";
  }
  for (const auto& [path, content] : b) EXPECT_TRUE(a.count(path)) << path << " only in " << actual;
}

/// One sequential run of the lab pipeline, shared by the tests.
class ExecutorsEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("executors_e2e");
    pipeline_ = texgrid::testing::write_lab_pipeline(dir_->path(), "executors");
    sequential_ok_ = run_texgrid("run " + pipeline_.string() + " -o " + (dir_->path() / "sequential").string() + " --quiet") == 0;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path dir() { return dir_->path(); }
  static inline TempDir* dir_ = nullptr;
  static inline fs::path pipeline_;
  static inline bool sequential_ok_ = false;
};

/// Each task's process measured itself: CPU seconds above zero and a peak resident set of at least
/// the few MiB any texgrid process holds, in the stage's record.
void expect_task_usage(const fs::path& stage_folder) {
  const auto record = nlohmann::json::parse(slurp(stage_folder / "stage.json"));
  ASSERT_TRUE(record.contains("tasks")) << stage_folder;
  ASSERT_FALSE(record["tasks"].empty()) << stage_folder;
  for (const auto& task : record["tasks"]) {
    ASSERT_TRUE(task.contains("cpu_seconds")) << stage_folder << ": " << task.dump();
    EXPECT_GT(task["cpu_seconds"].get<double>(), 0.0) << stage_folder;
    EXPECT_GT(task["max_rss_mib"].get<double>(), 4.0) << stage_folder;
    EXPECT_LT(task["max_rss_mib"].get<double>(), 16384.0) << stage_folder;
  }
}

}  // namespace

TEST_F(ExecutorsEndToEnd, LocalPoolGivesTheSequentialRunsFiles) {
  ASSERT_TRUE(sequential_ok_);
  const fs::path pool = dir() / "pool";
  ASSERT_EQ(run_texgrid("run " + pipeline_.string() + " -o " + pool.string() + " --executor local -j 3 --quiet"), 0);
  expect_same_artefacts(dir() / "sequential", pool);
  for (const char* stage : {"simulate", "build-openvdb", "mesh-openvdb"}) expect_task_usage(pool / stage);
  std::string table;
  const fs::path out = dir() / "again.txt";
  ASSERT_EQ(run_texgrid("run " + pipeline_.string() + " -o " + pool.string() + " -j 3", out), 0);
  EXPECT_EQ(slurp(out).find(" ran "), std::string::npos) << "an unchanged pipeline skips every stage\n" << slurp(out);
}

TEST_F(ExecutorsEndToEnd, SingleNodeSlurmGivesTheLocalRunsFiles) {
  if (const std::string tool = texgrid::testing::missing_slurm_tool(); !tool.empty())
    GTEST_SKIP() << tool << " not found: install slurm-wlm and munge (scripts/install_deps.sh) to run this test";
  ASSERT_TRUE(sequential_ok_);
  const texgrid::testing::SingleNodeSlurm slurm(std::string(TEXGRID_SOURCE_DIR) + "/scripts/slurm_single_node.sh",
                                                dir() / "cluster", dir() / "cluster.log");
  ASSERT_TRUE(slurm.started()) << slurp(dir() / "cluster.log");

  const fs::path work = dir() / "slurm";
  const fs::path err = dir() / "slurm_err.txt", out = dir() / "slurm_out.txt";
  const std::string run = "run " + pipeline_.string() + " -o " + work.string() + " --executor slurm --time 20:00 --mem 1G";
  ASSERT_EQ(run_texgrid(run, out, err), 0) << slurp(err);
  expect_same_artefacts(dir() / "sequential", work);
  EXPECT_TRUE(fs::exists(work / ".slurm" / "build-openvdb" / "task-0.log")) << "each task logs beside the work folder";
  for (const char* stage : {"simulate", "build-openvdb", "mesh-openvdb"}) expect_task_usage(work / stage);  // without accounting

  ASSERT_EQ(run_texgrid(run, out, err), 0) << slurp(err);
  EXPECT_EQ(slurp(out).find(" ran "), std::string::npos) << "an unchanged pipeline submits nothing\n" << slurp(out);

  // A mesh style that does not exist: that task fails, its sibling finishes and is kept, the
  // failure names the task's log, and the next run submits the failed task alone.
  const fs::path bad_pipeline = dir() / "bad_style.yaml";
  std::string text = slurp(pipeline_);
  text.replace(text.find("styles: [blocks]"), 16, "styles: [blocks, nosuchstyle]");
  std::ofstream(bad_pipeline) << text;
  const std::string bad_run = "run " + bad_pipeline.string() + " -o " + work.string() + " --executor slurm";
  EXPECT_EQ(run_texgrid(bad_run, out, err), 3) << slurp(err);
  const fs::path logs = work / ".slurm" / "mesh-openvdb";
  EXPECT_NE(slurp(err).find("stage mesh-openvdb failed: task 1"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find((logs / "task-1.log").string()), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("build-openvdb skipped (unchanged)"), std::string::npos) << "unchanged stages submit nothing\n" << slurp(err);
  EXPECT_TRUE(fs::exists(work / ".mesh-openvdb.resume" / "map_blocks.ply")) << "the finished task is kept";
  EXPECT_EQ(run_texgrid(bad_run, out, err), 3) << slurp(err);
  EXPECT_TRUE(fs::exists(logs / "task-1.log"));
  EXPECT_FALSE(fs::exists(logs / "task-0.log")) << "only the failed task is submitted again";
  EXPECT_TRUE(fs::exists(work / ".mesh-openvdb.resume" / "map_blocks.ply"));
  EXPECT_EQ(slurp(work / "mesh-openvdb" / "map_blocks.ply"), slurp(dir() / "sequential" / "mesh-openvdb" / "map_blocks.ply"))
      << "the last good stage stays in place";

  // Interrupted (SIGTERM once its jobs are queued): the run cancels every job it submitted, exits
  // with 128 + 15 and leaves the folder unlocked, its stages unfinished rather than half-written.
  const fs::path stopped = dir() / "interrupted";
  const fs::path rc_file = dir() / "interrupted_rc.txt";
  const std::string background = "'" + texgrid::testing::texgrid_binary() + "' run " + pipeline_.string() + " -o " +
                                 stopped.string() + " --executor slurm >/dev/null 2>" + err.string() + " & pid=$!; " +
                                 "for i in $(seq 300); do [ -n \"$(squeue -h -o %i 2>/dev/null)\" ] && break; sleep 0.1; done; " +
                                 "sleep 1; kill -TERM $pid; wait $pid; echo $? > " + rc_file.string();
  ASSERT_EQ(run_shell(background), 0);
  EXPECT_EQ(slurp(rc_file), "143\n") << slurp(err);
  EXPECT_NE(slurp(err).find("interrupted by signal 15: cancelled"), std::string::npos) << slurp(err);
  EXPECT_EQ(run_shell("test -z \"$(squeue -h -o %i)\""), 0) << "no job of the interrupted run is left in the queue";
  // the lock is free: a step outside a run says no run holds the folder (held, it would look for the stage)
  EXPECT_EQ(run_texgrid("run " + pipeline_.string() + " -o " + stopped.string() + " --stage-step prepare --stage nosuch", out, err), 2)
      << slurp(err);
  EXPECT_NE(slurp(err).find("none does"), std::string::npos) << slurp(err);
  for (const char* stage : {"build-openvdb", "mesh-openvdb"}) EXPECT_FALSE(fs::exists(stopped / stage)) << stage;
}

// The building (three storeys, a robot log per storey): `texgrid run` localizes every storey's
// log as its own task on that storey's map, and eval scores each against its storey's truth.
// Small preset (three stations, 12 robot frames per storey), 10 cm map, two tasks at a time.
// TEXGRID_BUILDING_PRESET=building runs the whole preset (60 stations, loops of 76-92 updates) and
// asserts that every storey's laser run beats its dead reckoning (docs/experiments.md).
TEST(BuildingPipeline, LocalizesEveryStoreyOnItsOwnMap) {
  const char* env_preset = std::getenv("TEXGRID_BUILDING_PRESET");
  const std::string preset = env_preset && *env_preset ? env_preset : "small";
  const TempDir dir("building_pipeline");
  const fs::path pipeline = dir.path() / "building.yaml";
  std::ofstream(pipeline) << "name: building\n"
                          << "simulate: {world: " << TEXGRID_SAMPLE_DATA << "/worlds/building.yaml, preset: " << preset
                          << ", seed: 1}\n"
                          << "register: false\n"
                          << "build: {backends: [openvdb], resolution: 0.1}\n"
                          << "floor: {}\n"
                          << "mesh: {styles: [blocks], format: ply}\n"
                          << "localize:\n  - {sensor: laser, particles: 200, seed: 1}\n"
                          << "eval: true\n";
  const fs::path work = dir.path() / "work", out = dir.path() / "out.txt", err = dir.path() / "err.txt";
  ASSERT_EQ(run_texgrid("run " + pipeline.string() + " -o " + work.string() + " -j 2", out, err), 0) << slurp(err);
  ASSERT_TRUE(fs::exists(work / "floor-openvdb" / "storeys.yaml"));
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const std::string storey = "storey_" + std::to_string(k);
    ASSERT_TRUE(fs::exists(work / "localize-laser" / storey / "trajectory_best.tum"));
    const auto summary = nlohmann::json::parse(slurp(work / "localize-laser" / storey / "summary.json"));
    EXPECT_EQ(summary.at("map").get<std::string>(), (work / "floor-openvdb" / storey / "floor.yaml").string());
    EXPECT_EQ(summary.at("log").get<std::string>(), (work / "simulate" / "robot" / storey).string());
    const auto truth = nlohmann::json::parse(slurp(work / "eval" / ("laser_" + storey + "_vs_truth.json")));
    EXPECT_EQ(truth.at("reference").get<std::string>(), (work / "simulate" / "robot" / storey / "groundtruth.tum").string());
    const double mean = truth.at("mean_xy_m").get<double>();
    std::cerr << storey << ": laser mean " << mean << " m, max " << truth.at("max_xy_m").get<double>() << " m\n";
    EXPECT_LT(mean, 0.5) << "tracked on " << storey << "'s map (12 frames; docs/experiments.md)";
    if (preset != "small") {
      const fs::path dr = dir.path() / ("dead_reckoning_" + storey + ".json");
      ASSERT_EQ(run_texgrid("eval " + (work / "localize-laser" / storey / "dead_reckoning.tum").string() + " " +
                            (work / "simulate" / "robot" / storey / "groundtruth.tum").string() + " --json", dr), 0);
      const double dr_mean = nlohmann::json::parse(slurp(dr)).at("mean_xy_m").get<double>();
      std::cerr << storey << ": dead reckoning mean " << dr_mean << " m\n";
      EXPECT_LT(mean, 0.5 * dr_mean) << storey << ": the laser beats odometry over the whole loop";
      EXPECT_LT(truth.at("max_xy_m").get<double>(), 0.5) << storey;
    }
    EXPECT_TRUE(fs::exists(work / "eval" / ("all_sensors_" + storey + ".png")));
  }
  EXPECT_NE(slurp(out).find("storey 2: laser"), std::string::npos) << "the table names each storey's run\n" << slurp(out);
}
