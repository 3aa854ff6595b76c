// Scan insertion, side by side: OctoMap at its best settings against texgrid's OpenVDB and OctoMap
// backends, on the same scans at the same resolution and max range, in one run.
// Inputs: `grid_insert_bench [small|demo|sun3d|all]` (default all): the simulated lab at the
// small and demo presets (true poses) and the real SUN3D study room (skipped when absent).
// OctoMap (Debian's liboctomap, built without OpenMP: one thread) is timed from its point cloud to
// one updateInnerOccupancy after lazy insertion, colour averaging per point included; texgrid from
// its cloud to freeze() (the read-only map: occupied and free voxels, colours, faces), with its TBB
// thread count and with one thread. Both rays per distinct end voxel: OctoMap's discretize = true
// is texgrid's own merging. Each contender runs in a forked child: wall, CPU (user + system, all
// threads) and peak memory growth are its own. TEXGRID_GRID_PLAIN=1 adds the call without
// discretize / lazy evaluation; TEXGRID_GRID_NO_RAYS=1 leaves out insertPointCloudRays.
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/info.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bench/grid_insert_bench_inputs.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/data_paths.hpp"

namespace {

using namespace texgrid::bench;

struct Measured {
  double seconds = 0.0;      ///< wall clock
  double cpu_seconds = 0.0;  ///< user + system, all threads
  double peak_mib = 0.0;     ///< VmHWM growth during the run
  double voxels = 0.0;       ///< occupied voxels at the end (the same work: these should agree)
  bool ok = false;
};

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double proc_status_mib(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == field) {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0.0;
}

std::string load() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Runs `body` in a child process. The body calls `done()` when its map is complete: time and peak
/// memory growth are taken there; what follows (counting occupied voxels) is not measured.
using Done = std::function<void()>;
Measured in_child(const std::function<double(const Done& done)>& body) {
  int fds[2];
  if (pipe(fds) != 0) std::abort();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::ofstream("/proc/self/clear_refs") << "5";  // reset VmHWM to the current RSS
    const double rss_before = proc_status_mib("VmRSS:");
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    Measured m;
    m.voxels = body([&] {
      m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      m.cpu_seconds = cpu_seconds() - cpu_start;
      m.peak_mib = proc_status_mib("VmHWM:") - rss_before;
    });
    m.ok = true;
    if (write(fds[1], &m, sizeof(m)) != sizeof(m)) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Measured m;
  if (read(fds[0], &m, sizeof(m)) != sizeof(m)) std::fprintf(stderr, "child failed\n");
  close(fds[0]);
  waitpid(pid, nullptr, 0);
  return m;
}

template <class Tree>
double octomap_run(const GridInput& in, OctomapCall call, const Done& done) {
  Tree tree(in.resolution);
  octomap_insert(tree, in.scans, in.max_range, call);
  done();
  return octomap_occupied_voxels(tree);
}

double texgrid_run(const GridInput& in, texgrid::pipeline::Backend backend, int threads, const Done& done) {
  texgrid::pipeline::GridConfig config;
  config.resolution = in.resolution;
  config.max_range = in.max_range;
  config.threads = threads;
  auto grid = texgrid::pipeline::make_textured_grid(backend, config);
  for (const Scan& scan : in.scans) (void)grid->insert_scan(scan.cloud, scan.T_world_sensor);
  const texgrid::pipeline::FrozenGrid frozen = grid->freeze();
  done();
  return static_cast<double>(frozen.occupied().size());
}

void run_input(const GridInput& in) {
  using texgrid::pipeline::Backend;
  const int threads = tbb::info::default_concurrency();
  std::printf("\n%s: %zu scan(s), %zu points, %.2f m voxels, %.1f m max range; load at start %s\n", in.name.c_str(),
              in.scans.size(), in.points(), in.resolution, in.max_range, load().c_str());
  struct Row {
    std::string name;
    Measured m;
  };
  std::vector<Row> rows;
  const auto add = [&](std::string name, const std::function<double(const Done&)>& body) {
    rows.push_back({std::move(name), in_child(body)});
    std::fprintf(stderr, "  %s: %.2f s wall, %.2f s CPU\n", rows.back().name.c_str(), rows.back().m.seconds,
                 rows.back().m.cpu_seconds);
  };
  add("octomap ColorOcTree discretize+lazy, 1 thr", [&](const Done& d) {
    return octomap_run<octomap::ColorOcTree>(in, OctomapCall::kDiscretize, d);
  });
  if (!std::getenv("TEXGRID_GRID_NO_RAYS"))
    add("octomap ColorOcTree insertPointCloudRays, 1 thr",
        [&](const Done& d) { return octomap_run<octomap::ColorOcTree>(in, OctomapCall::kRays, d); });
  if (std::getenv("TEXGRID_GRID_PLAIN"))
    add("octomap ColorOcTree plain (no discretize/lazy)", [&](const Done& d) {
      return octomap_run<octomap::ColorOcTree>(in, OctomapCall::kPlain, d);
    });
  add("octomap OcTree no colour discretize+lazy, 1 thr",
      [&](const Done& d) { return octomap_run<octomap::OcTree>(in, OctomapCall::kDiscretize, d); });
  add("texgrid openvdb + freeze, " + std::to_string(threads) + " thr",
      [&](const Done& d) { return texgrid_run(in, Backend::kOpenVdb, 0, d); });
  add("texgrid openvdb + freeze, 1 thr", [&](const Done& d) { return texgrid_run(in, Backend::kOpenVdb, 1, d); });
  add("texgrid octomap backend + freeze, " + std::to_string(threads) + " thr",
      [&](const Done& d) { return texgrid_run(in, Backend::kOctomap, 0, d); });
  const Measured& peer = rows.front().m;  // OctoMap's best colour call is the reference of the ratios
  std::printf("%-50s %8s %8s %11s %9s %9s %8s %9s\n", "contender", "wall s", "cpu s", "points/s", "wall x", "cpu x",
              "peak MiB", "occupied");
  for (const Row& r : rows) {
    if (!r.m.ok) {
      std::printf("%-50s failed\n", r.name.c_str());
      continue;
    }
    std::printf("%-50s %8.3f %8.3f %11.0f %8.2fx %8.2fx %8.1f %9.0f\n", r.name.c_str(), r.m.seconds, r.m.cpu_seconds,
                double(in.points()) / r.m.seconds, peer.seconds / r.m.seconds, peer.cpu_seconds / r.m.cpu_seconds,
                r.m.peak_mib, r.m.voxels);
  }
  std::printf("ratios: against the first row (x = faster); load at end %s\n", load().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "all";
  if (which != "all" && which != "small" && which != "demo" && which != "sun3d") {
    std::fprintf(stderr, "usage: grid_insert_bench [small|demo|sun3d|all]\n");
    return 1;
  }
  std::printf("grid insertion: %ld cores online; texgrid's TBB default %d threads; OctoMap %s\n",
              sysconf(_SC_NPROCESSORS_ONLN), tbb::info::default_concurrency(),
              "single-threaded (Debian's liboctomap has no OpenMP)");
  if (which == "all" || which == "small") run_input(lab_input("small"));
  if (which == "all" || which == "demo") run_input(lab_input("demo"));
  if (which == "all" || which == "sun3d") {
    if (auto sun3d = sun3d_input()) run_input(*sun3d);
    else std::printf("\nsun3d_studyroom: skipped (%s absent)\n", texgrid::testing::real_data("sun3d_mit76_studyroom").c_str());
  }
  return 0;
}
