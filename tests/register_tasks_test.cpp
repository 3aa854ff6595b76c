// `texgrid register` as independent tasks (--grow, --pairs I/N, --solve) against the one-process
// register on the simulated lab (small preset, seed 3: three stations from perturbed poses): the
// same scans.yaml, byte for byte, by hand and through `texgrid run` (register: {tasks: 2}) under
// the local pool and a single-node Slurm; bad task files exit 2 (a bad command line 1) and write nothing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "testing/data_paths.hpp"
#include "testing/slurm_cluster.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::run_shell;
using texgrid::testing::run_texgrid;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;

namespace {

/// The lab simulated once and registered in one process, shared by the tests.
class RegisterTasks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("register_tasks");
    const std::string world = texgrid::testing::sample_data("worlds/lab.yaml").string();
    ok_ = run_texgrid("simulate " + world + " -o " + (dir() / "sim").string() + " --preset small --seed 3 --quiet") == 0 &&
          run_texgrid("register " + scans() + " -o " + (dir() / "one" / "scans.yaml").string() + " --voxel 0.1 --quiet") == 0;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path dir() { return dir_->path(); }
  static std::string scans() { return (dir() / "sim" / "scans.yaml").string(); }
  /// `texgrid register SCANS --voxel 0.1 ARGS`, stderr into `err`.
  static int reg(const std::string& args, const fs::path& err = "/dev/null") {
    return run_texgrid("register " + scans() + " --voxel 0.1 --quiet " + args, "/dev/null", err);
  }
  static inline TempDir* dir_ = nullptr;
  static inline bool ok_ = false;
};

TEST_F(RegisterTasks, GrowPairsSolveWriteTheOneProcessScans) {
  ASSERT_TRUE(ok_);
  const fs::path t = dir() / "tasks";
  fs::create_directories(t);
  ASSERT_EQ(reg("--grow -o " + (t / "grown.json").string()), 0);
  const auto grown = nlohmann::json::parse(slurp(t / "grown.json"));
  ASSERT_GE(grown.at("pairs").size(), 2u) << "each of the two shares gets a pair";
  for (const char* share : {"1/2", "2/2"})
    ASSERT_EQ(reg("--pairs " + std::string(share) + " --grown " + (t / "grown.json").string() + " -o " +
                  (t / ("pairs_" + std::string(1, share[0]) + ".json")).string()), 0) << share;
  const auto first = nlohmann::json::parse(slurp(t / "pairs_1.json")), second = nlohmann::json::parse(slurp(t / "pairs_2.json"));
  EXPECT_EQ(first.at("pairs").size() + second.at("pairs").size(), grown.at("pairs").size());
  EXPECT_FALSE(first.at("pairs").empty());
  EXPECT_FALSE(second.at("pairs").empty());
  ASSERT_EQ(reg("--solve " + (t / "pairs_2.json").string() + " " + (t / "pairs_1.json").string() + " --grown " +
                (t / "grown.json").string() + " -o " + (dir() / "tasks_out" / "scans.yaml").string()), 0);
  // the same folder depth, so the scan files' relative paths are the same too
  EXPECT_TRUE(slurp(dir() / "one" / "scans.yaml") == slurp(dir() / "tasks_out" / "scans.yaml"))
      << slurp(dir() / "one" / "scans.yaml") << "\n---\n" << slurp(dir() / "tasks_out" / "scans.yaml");
  EXPECT_NE(slurp(dir() / "one" / "scans.yaml"), slurp(scans())) << "registration moved the scans";
}

TEST_F(RegisterTasks, BadTaskFilesExit2AndWriteNothing) {
  ASSERT_TRUE(ok_);
  const fs::path t = dir() / "bad";
  fs::create_directories(t);
  const fs::path err = t / "err.txt", out = t / "out.yaml";
  ASSERT_EQ(reg("--grow -o " + (t / "grown.json").string()), 0);
  ASSERT_EQ(reg("--pairs 1/2 --grown " + (t / "grown.json").string() + " -o " + (t / "p1.json").string()), 0);
  const std::string grown = " --grown " + (t / "grown.json").string();
  // a share missing
  EXPECT_EQ(reg("--solve " + (t / "p1.json").string() + grown + " -o " + out.string(), err), 2);
  EXPECT_NE(slurp(err).find("no pair file holds pair"), std::string::npos) << slurp(err);
  // a pair file measured from another grown map
  std::string other = slurp(t / "grown.json");
  other.insert(other.size() - 2, " ");
  std::ofstream(t / "other.json") << other;
  EXPECT_EQ(reg("--solve " + (t / "p1.json").string() + " --grown " + (t / "other.json").string() + " -o " + out.string(), err), 2);
  EXPECT_NE(slurp(err).find("grown_fnv1a64"), std::string::npos) << slurp(err);
  // a share given twice
  EXPECT_EQ(reg("--solve " + (t / "p1.json").string() + " " + (t / "p1.json").string() + grown + " -o " + out.string(), err), 2);
  EXPECT_NE(slurp(err).find("also in another pair file"), std::string::npos) << slurp(err);
  // truncated JSON names the file and the byte
  const std::string text = slurp(t / "p1.json");
  std::ofstream(t / "cut.json") << text.substr(0, text.size() / 2);
  EXPECT_EQ(reg("--solve " + (t / "cut.json").string() + grown + " -o " + out.string(), err), 2);
  EXPECT_NE(slurp(err).find((t / "cut.json").string() + ": not JSON at byte"), std::string::npos) << slurp(err);
  // a field of the wrong type names the file and the field
  nlohmann::json j = nlohmann::json::parse(slurp(t / "grown.json"));
  j["order"] = "first";
  std::ofstream(t / "typed.json") << j.dump();
  EXPECT_EQ(reg("--pairs 1/2 --grown " + (t / "typed.json").string() + " -o " + out.string(), err), 2);
  EXPECT_NE(slurp(err).find("typed.json"), std::string::npos) << slurp(err);
  // shares and modes: usage errors (exit 1)
  EXPECT_EQ(reg("--pairs 3/2" + grown + " -o " + out.string(), err), 1);
  EXPECT_NE(slurp(err).find("1 <= I <= N"), std::string::npos) << slurp(err);
  EXPECT_EQ(reg("--pairs 1/2 -o " + out.string(), err), 1);
  EXPECT_EQ(reg("--grow --level -o " + out.string(), err), 1);
  EXPECT_FALSE(fs::exists(out));
}

/// The lab registered by `texgrid run`, in one process or as a map task, two pair tasks and a solve.
fs::path write_pipeline(const fs::path& dir, const std::string& name, int tasks) {
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "name: " << name << "\n"
                   << "simulate: {world: " << texgrid::testing::sample_data("worlds/lab.yaml").string()
                   << ", preset: small, seed: 3}\n"
                   << "register: {voxel: 0.1" << (tasks > 0 ? ", tasks: " + std::to_string(tasks) : "") << "}\n"
                   << "build: {backends: [openvdb], resolution: 0.2}\n"
                   << "floor: {}\nmesh: {styles: [blocks], format: ply}\neval: false\n";
  return p;
}

}  // namespace

TEST_F(RegisterTasks, PipelineTasksGiveTheOneProcessScansUnderBothExecutors) {
  ASSERT_TRUE(ok_);
  const fs::path err = dir() / "run_err.txt";
  ASSERT_EQ(run_texgrid("run " + write_pipeline(dir(), "one", 0).string() + " -o " + (dir() / "w_one").string() + " --quiet",
                        "/dev/null", err), 0) << slurp(err);
  const std::string tasks = "run " + write_pipeline(dir(), "tasks", 2).string() + " --quiet -o ";
  ASSERT_EQ(run_texgrid(tasks + (dir() / "w_pool").string() + " --executor local -j 2", "/dev/null", err), 0) << slurp(err);
  const std::string expected = slurp(dir() / "w_one" / "register" / "scans.yaml");
  ASSERT_FALSE(expected.empty());
  EXPECT_TRUE(expected == slurp(dir() / "w_pool" / "register" / "scans.yaml"));
  EXPECT_TRUE(fs::exists(dir() / "w_pool" / "register" / "pairs_2.json"));
  EXPECT_TRUE(slurp(dir() / "w_one" / "build-openvdb" / "map.yaml").size() > 0);
  const auto record = nlohmann::json::parse(slurp(dir() / "w_pool" / "register" / "stage.json"));
  EXPECT_EQ(record.at("tasks").size(), 3u) << "two pair tasks and the solve";

  if (const std::string tool = texgrid::testing::missing_slurm_tool(); !tool.empty())
    GTEST_SKIP() << tool << " not found: install slurm-wlm and munge (scripts/install_deps.sh) for the Slurm half";
  const texgrid::testing::SingleNodeSlurm slurm(std::string(TEXGRID_SOURCE_DIR) + "/scripts/slurm_single_node.sh",
                                                dir() / "cluster", dir() / "cluster.log");
  ASSERT_TRUE(slurm.started()) << slurp(dir() / "cluster.log");
  ASSERT_EQ(run_texgrid(tasks + (dir() / "w_slurm").string() + " --executor slurm --time 20:00 --mem 1G", "/dev/null", err), 0)
      << slurp(err);
  EXPECT_TRUE(expected == slurp(dir() / "w_slurm" / "register" / "scans.yaml"));
  EXPECT_TRUE(fs::exists(dir() / "w_slurm" / ".slurm" / "register" / "task-1.log")) << "a job array of the pair tasks";
}
