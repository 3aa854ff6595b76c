// Whole processes, side by side, as a new user would time them: `texgrid build` against a small
// OctoMap program (this binary's `octomap` mode) that reads the same scans with texgrid's readers,
// inserts them with OctoMap's best settings (ColorOcTree, insertPointCloud with discretize = true and
// lazy evaluation, averageNodeColor per point, one updateInnerOccupancy) and writes grid.ot (with
// colours) and grid.bt. Each process is timed by wait4: wall, user + system CPU, peak RSS.
//   grid_insert_bench_process [demo|small|SCANS.yaml]   (default demo; rounds: TEXGRID_GRID_ROUNDS, 3)
//   grid_insert_bench_process octomap SCANS.yaml OUTDIR RESOLUTION MAX_RANGE
//   grid_insert_bench_process write demo|small DIR   (only writes the preset's scans, for perf stat)
// A preset's scans (simulated lab, true poses) are written as binary PLY first, not timed.
#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/grid_insert_bench_inputs.hpp"
#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"

namespace {

namespace fs = std::filesystem;
using namespace texgrid;
using namespace texgrid::bench;

constexpr double kResolution = 0.05, kMaxRange = 8.0;

int octomap_main(const fs::path& scans_yaml, const fs::path& out, double resolution, double max_range) {
  auto set = formats::read_scan_set(scans_yaml);
  if (!set) {
    std::fprintf(stderr, "%s\n", set.error().message.c_str());
    return 2;
  }
  octomap::ColorOcTree tree(resolution);
  for (const auto& entry : set->scans) {
    auto read = formats::read_scan_cloud(*set, entry);
    if (!read) {
      std::fprintf(stderr, "%s\n", read.error().message.c_str());
      return 2;
    }
    octomap_insert_scan(tree, {std::move(read->cloud), read->T_world_cloud}, max_range, OctomapCall::kDiscretize);
  }
  tree.updateInnerOccupancy();
  fs::create_directories(out);
  if (!tree.write((out / "grid.ot").string()) || !tree.writeBinary((out / "grid.bt").string())) {
    std::fprintf(stderr, "%s: cannot write\n", out.string().c_str());
    return 2;
  }
  return 0;
}

struct ProcessTime {
  double wall = 0, cpu = 0, peak_mib = 0;
  int status = -1;
};

ProcessTime run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ProcessTime t;
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.cpu = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
          1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  t.peak_mib = double(usage.ru_maxrss) / 1024.0;
  t.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return t;
}

std::string load() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Writes a preset's scans as binary PLY with their true poses; returns the scans.yaml.
fs::path write_preset(const std::string& preset, const fs::path& dir) {
  GridInput in = lab_input(preset);
  formats::ScanSet set;
  set.base_dir = dir;
  for (std::size_t i = 0; i < in.scans.size(); ++i) {
    const std::string file = fmt::format("scan_{}.ply", i);
    if (!formats::write_cloud(dir / file, in.scans[i].cloud).ok()) throw std::runtime_error("cannot write " + file);
    set.scans.push_back({fmt::format("scan_{}", i), file, in.scans[i].T_world_sensor});
  }
  if (!formats::write_scan_set(dir / "scans.yaml", set).ok()) throw std::runtime_error("cannot write scans.yaml");
  std::printf("%s: %zu scans, %zu points, written to %s\n", preset.c_str(), in.scans.size(), in.points(),
              dir.string().c_str());
  return dir / "scans.yaml";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "octomap")
    return octomap_main(argv[2], argv[3], std::atof(argv[4]), std::atof(argv[5]));
  if (argc == 4 && std::string(argv[1]) == "write") {
    fs::create_directories(argv[3]);
    write_preset(argv[2], argv[3]);
    return 0;
  }
  const std::string input = argc > 1 ? argv[1] : "demo";
  const fs::path dir = fs::temp_directory_path() / fmt::format("texgrid_grid_process_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path scans = input == "demo" || input == "small" ? write_preset(input, dir) : fs::path(input);
  const char* rounds_env = std::getenv("TEXGRID_GRID_ROUNDS");
  const int rounds = std::max(1, rounds_env ? std::atoi(rounds_env) : 3);
  const std::string res = fmt::format("{}", kResolution), range = fmt::format("{}", kMaxRange);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  struct Contender {
    std::string name;
    std::vector<std::string> args;
    std::vector<ProcessTime> times;
  };
  std::vector<Contender> contenders = {
      {"octomap program: read + ColorOcTree best + .ot/.bt, 1 thr",
       {self, "octomap", scans.string(), (dir / "octomap").string(), res, range}, {}},
      {"texgrid build (openvdb), all threads",
       {TEXGRID_CLI, "-q", "build", scans.string(), "-o", (dir / "vdb").string(), "--resolution", res, "--max-range",
        range}, {}},
      {"texgrid build (openvdb), --threads 1",
       {TEXGRID_CLI, "-q", "build", scans.string(), "-o", (dir / "vdb1").string(), "--resolution", res,
        "--max-range", range, "--threads", "1"}, {}},
      {"texgrid build --backend octomap, all threads",
       {TEXGRID_CLI, "-q", "build", scans.string(), "-o", (dir / "ot").string(), "--resolution", res, "--max-range",
        range, "--backend", "octomap"}, {}},
  };
  std::printf("whole processes on %s, %s m voxels, %s m max range, %ld cores; load at start %s\n",
              scans.string().c_str(), res.c_str(), range.c_str(), sysconf(_SC_NPROCESSORS_ONLN), load().c_str());
  for (int r = 0; r < rounds; ++r)
    for (auto& c : contenders) {
      fs::remove_all(dir / "octomap");
      for (const char* d : {"vdb", "vdb1", "ot"}) fs::remove_all(dir / d);
      c.times.push_back(run_process(c.args));
      const ProcessTime& t = c.times.back();
      std::fprintf(stderr, "  %s: exit %d, %.2f s wall, %.2f s CPU\n", c.name.c_str(), t.status, t.wall, t.cpu);
    }
  // Best round by CPU (the least disturbed by the other processes on the machine), and the range.
  const auto by_cpu = [](std::vector<ProcessTime> v) {
    std::sort(v.begin(), v.end(), [](const ProcessTime& a, const ProcessTime& b) { return a.cpu < b.cpu; });
    return v;
  };
  const ProcessTime peer = by_cpu(contenders.front().times).front();
  std::printf("%-56s %5s %8s %8s %8s %8s %9s %15s\n", "process (best round by CPU)", "exit", "wall s", "cpu s",
              "wall x", "cpu x", "peak MiB", "cpu s range");
  for (const auto& c : contenders) {
    const auto sorted = by_cpu(c.times);
    const ProcessTime& t = sorted.front();
    std::printf("%-56s %5d %8.2f %8.2f %7.2fx %7.2fx %9.1f %7.2f-%-7.2f\n", c.name.c_str(), t.status, t.wall, t.cpu,
                peer.wall / t.wall, peer.cpu / t.cpu, t.peak_mib, t.cpu, sorted.back().cpu);
  }
  std::printf("ratios against the OctoMap program (x = faster); load at end %s\n", load().c_str());
  fs::remove_all(dir);
  return 0;
}
