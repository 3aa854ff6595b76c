// `texgrid run` end to end on a small simulated world: a run killed mid-stage leaves no half-written
// stage, and re-running it gives the same artefacts as an uninterrupted run; a third run skips all.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "testing/lab_pipeline.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;

namespace {

int run_texgrid(const std::vector<std::string>& args, std::string* stdout_text = nullptr) {
  std::string cmd = TEXGRID_BINARY;
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  std::string out;
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  if (stdout_text) *stdout_text = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Starts `texgrid run` and SIGKILLs it once the build stage is under way (or after 120 s).
void run_and_kill(const fs::path& pipeline, const fs::path& work) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stderr);
    ::freopen("/dev/null", "w", stdout);
    ::execl(TEXGRID_BINARY, TEXGRID_BINARY, "run", pipeline.c_str(), "-o", work.c_str(), "--quiet", nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline && !fs::exists(work / ".build-openvdb.partial"))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace

TEST(RunnerEndToEnd, KilledRunReRunsToTheSameResult) {
  const TempDir dir("runner_e2e");
  const fs::path pipeline = texgrid::testing::write_lab_pipeline(dir, "e2e");
  const fs::path whole = dir / "whole", killed = dir / "killed";
  ASSERT_EQ(run_texgrid({"run", pipeline.string(), "-o", whole.string(), "--quiet"}), 0);

  run_and_kill(pipeline, killed);
  EXPECT_FALSE(fs::exists(killed / "build-openvdb" / "stage.json")) << "the killed stage must not look finished";
  std::string table;
  ASSERT_EQ(run_texgrid({"run", pipeline.string(), "-o", killed.string(), "--quiet"}, &table), 0);
  EXPECT_NE(table.find("skipped"), std::string::npos) << "stages finished before the kill are reused\n" << table;
  for (const auto& entry : fs::directory_iterator(killed))
    EXPECT_FALSE(entry.path().filename().string().ends_with(".partial")) << entry.path();

  for (const char* file : {"build-openvdb/voxels.ply", "floor-openvdb/floor.pgm", "floor-openvdb/floor.yaml",
                           "mesh-openvdb/map_blocks.ply", "simulate/scans/scan_00.ply"}) {
    ASSERT_TRUE(fs::exists(whole / file)) << file;
    EXPECT_EQ(slurp(whole / file), slurp(killed / file)) << file << " differs between the killed and whole runs";
  }

  ASSERT_EQ(run_texgrid({"run", pipeline.string(), "-o", killed.string(), "--quiet"}, &table), 0);
  EXPECT_EQ(table.find(" ran "), std::string::npos) << "an unchanged pipeline must skip every stage\n" << table;
}
