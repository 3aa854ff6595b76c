// Start-up of the `texgrid` front: wall time, CPU time, peak memory and shared objects loaded for
// `--help`, `--version`, `info` on a small PLY, and for subcommands run from their own programs
// (both processes counted): `register --help`, `build --help`, `convert --help`, a small PLY
// converted to PCD and ingested as a scan folder, optionally beside another texgrid binary (an older build) on the same runs. Usage: startup_bench [TEXGRID [BASELINE_TEXGRID]] [--runs N]
#include <fmt/format.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Run {
  double wall_ms = 0, cpu_ms = 0, max_rss_mib = 0;
  int exit_code = -1;
};

/// Runs argv with stdout and stderr to /dev/null (plus `extra_env`), returns its rusage figures.
Run run_once(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {}) {
  std::vector<std::string> env_storage(extra_env);
  for (char** e = environ; *e != nullptr; ++e) env_storage.emplace_back(*e);
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env_storage) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  Run run;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data()) != 0) return run;
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  run.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  posix_spawn_file_actions_destroy(&actions);
  const auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec / 1e3; };
  run.cpu_ms = ms(usage.ru_utime) + ms(usage.ru_stime);
  run.max_rss_mib = usage.ru_maxrss / 1024.0;  // KiB on Linux
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

/// Shared objects the dynamic loader maps for argv (ld.so's own trace, LD_DEBUG=files).
int loaded_objects(const std::vector<std::string>& args, const fs::path& scratch) {
  const fs::path trace = scratch / "ld_trace";
  run_once(args, {"LD_DEBUG=files", "LD_DEBUG_OUTPUT=" + trace.string()});
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scratch)) {
    if (entry.path().filename().string().rfind("ld_trace", 0) != 0) continue;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line);) count += line.find("generating link map") != std::string::npos;
    fs::remove(entry.path());
  }
  return count;
}

void write_small_ply(const fs::path& path) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (int i = 0; i < 1000; ++i) out << fmt::format("{} {} {} {} {} {}\n", i % 10, (i / 10) % 10, i / 100, i % 256, 7, 9);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> binaries;
  int runs = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else binaries.push_back(fs::absolute(arg).string());
  }
  if (binaries.empty()) binaries.push_back(TEXGRID_BINARY);
  const fs::path scratch = fs::temp_directory_path() / fmt::format("texgrid_startup_bench_{}", getpid());
  fs::create_directories(scratch);
  const fs::path ply = scratch / "small.ply";
  write_small_ply(ply);
  fs::create_directories(scratch / "clouds");
  fs::copy_file(ply, scratch / "clouds" / "small.ply");

  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"--help", {"--help"}}, {"--version", {"--version"}}, {"info small.ply (1,000 points)", {"info", ply.string()}},
      {"register --help (front + its program)", {"register", "--help"}},
      {"build --help (front + its program)", {"build", "--help"}},
      {"convert --help (front + its program)", {"convert", "--help"}},
      {"convert small.ply -> small.pcd", {"-q", "convert", ply.string(), (scratch / "small.pcd").string()}},
      {"ingest scans clouds/ (small.ply) -> scans.yaml",
       {"-q", "ingest", "scans", (scratch / "clouds").string(), "-o", (scratch / "set" / "scans.yaml").string()}}};
  fmt::print("{} runs each, median wall and CPU, largest peak RSS; no threads of the bench's own\n", runs);
  fmt::print("| binary | command | wall ms | CPU ms | max RSS MiB | shared objects | exit |\n|---|---|---|---|---|---|---|\n");
  for (const auto& binary : binaries) {
    for (const auto& [label, args] : cases) {
      std::vector<std::string> full = {binary};
      full.insert(full.end(), args.begin(), args.end());
      std::vector<double> wall, cpu;
      double rss = 0;
      int code = 0;
      for (int r = 0; r < runs; ++r) {
        const Run run = run_once(full);
        wall.push_back(run.wall_ms);
        cpu.push_back(run.cpu_ms);
        rss = std::max(rss, run.max_rss_mib);
        code = run.exit_code;
      }
      std::sort(wall.begin(), wall.end());
      std::sort(cpu.begin(), cpu.end());
      fmt::print("| {} | {} | {:.1f} | {:.1f} | {:.1f} | {} | {} |\n", binary, label, wall[wall.size() / 2],
                 cpu[cpu.size() / 2], rss, loaded_objects(full, scratch), code);
    }
  }
  std::error_code ec;
  fs::remove_all(scratch, ec);
  return 0;
}
