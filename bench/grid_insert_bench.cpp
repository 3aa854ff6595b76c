// Scan insertion, side by side: the plain OctoMap call a user writes today
// (ColorOcTree::insertPointCloud + averageNodeColor per point) against texgrid's OctoMap and
// OpenVDB backends, on the same synthetic lab scans (12 x 15 x 2.5 m box room, 200k points per scan,
// 5 cm, 8 m max range). Each contender runs in its own forked child so peak memory (VmHWM) is its own.
#include <octomap/ColorOcTree.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/grid/textured_grid.hpp"
#include "testing/grid_scenes.hpp"

namespace {

using texgrid::formats::ColorCloud;
using texgrid::formats::Pose3;

struct Scan {
  ColorCloud cloud;  ///< sensor frame
  Pose3 T_world_sensor;
};

struct Measured {
  double seconds = 0.0;      ///< wall clock
  double cpu_seconds = 0.0;  ///< user + system, all threads (robust when the machine is shared)
  double peak_mib = 0.0;    ///< VmHWM growth during the run
  double voxels = 0.0;      ///< occupied voxels at the end (sanity: all three should be close)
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

/// Runs `body` in a child process. The body calls `done()` once the scans are in: time and peak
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

double plain_octomap(const std::vector<Scan>& scans, double resolution, double max_range, const Done& done) {
  octomap::ColorOcTree tree(resolution);
  for (const Scan& scan : scans) {
    octomap::Pointcloud pc;
    pc.reserve(scan.cloud.size());
    std::vector<Eigen::Vector3d> world;
    for (const auto& p : scan.cloud.points) {
      const Eigen::Vector3d w = scan.T_world_sensor * p.cast<double>();
      pc.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
      world.push_back(w);
    }
    const Eigen::Vector3d o = scan.T_world_sensor.translation();
    tree.insertPointCloud(pc, octomap::point3d(float(o.x()), float(o.y()), float(o.z())), max_range);
    for (std::size_t i = 0; i < world.size(); ++i) {
      if ((world[i] - o).norm() > max_range) continue;
      const auto& c = scan.cloud.colors[i];
      tree.averageNodeColor(float(world[i].x()), float(world[i].y()), float(world[i].z()), c.r, c.g, c.b);
    }
  }
  tree.updateInnerOccupancy();
  done();
  double occupied = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) occupied += std::pow(8.0, tree.getTreeDepth() - it.getDepth());
  }
  return occupied;
}

double texgrid_backend(texgrid::pipeline::Backend backend, const std::vector<Scan>& scans, double resolution,
                       double max_range, const Done& done) {
  texgrid::pipeline::GridConfig config;
  config.resolution = resolution;
  config.max_range = max_range;
  auto grid = texgrid::pipeline::make_textured_grid(backend, config);
  for (const Scan& scan : scans) (void)grid->insert_scan(scan.cloud, scan.T_world_sensor);
  done();
  return static_cast<double>(grid->freeze().occupied().size());
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t points = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200000;
  const int scan_count = argc > 2 ? std::atoi(argv[2]) : 2;
  const double resolution = 0.05, max_range = 8.0;
  texgrid::testing::AnalyticBoxRoom lab;  // the seed paper's lab: roughly 12 x 15 x 2.5 m
  lab.min = {-6.0, -7.5, 0.0};
  lab.max = {6.0, 7.5, 2.5};
  const Eigen::Vector3d stations[] = {{-1.0, -1.5, 1.5}, {1.5, 2.0, 1.5}, {0.0, 0.0, 1.5}};
  std::vector<Scan> scans;
  std::size_t total = 0;
  for (int i = 0; i < scan_count; ++i) {
    const Eigen::Vector3d& s = stations[i % 3];
    scans.push_back({texgrid::testing::scan_room(lab, s, points, 0.006, 100 + i), texgrid::testing::at(s)});
    total += points;
  }
  std::printf("grid insertion: %d scan(s) x %zu points, %.2f m voxels, %.1f m max range, %ld cores\n", scan_count,
              points, resolution, max_range, sysconf(_SC_NPROCESSORS_ONLN));
  const Measured plain = in_child([&](const Done& done) { return plain_octomap(scans, resolution, max_range, done); });
  const Measured oct = in_child([&](const Done& done) {
    return texgrid_backend(texgrid::pipeline::Backend::kOctomap, scans, resolution, max_range, done);
  });
  const Measured vdb = in_child([&](const Done& done) {
    return texgrid_backend(texgrid::pipeline::Backend::kOpenVdb, scans, resolution, max_range, done);
  });
  std::printf("%-44s %9s %12s %8s %9s %10s %8s %9s\n", "contender", "wall s", "points/s", "speedup", "cpu s",
              "cpu ratio", "peak MiB", "occupied");
  const auto row = [&](const char* name, const Measured& m) {
    std::printf("%-44s %9.3f %12.0f %7.1fx %9.3f %9.1fx %8.1f %9.0f\n", name, m.seconds, total / m.seconds,
                plain.seconds / m.seconds, m.cpu_seconds, plain.cpu_seconds / m.cpu_seconds, m.peak_mib, m.voxels);
  };
  row("octomap ColorOcTree insertPointCloud+avgColor", plain);
  row("texgrid octomap backend", oct);
  row("texgrid openvdb backend", vdb);
  std::printf("openvdb / plain octomap: %.1fx faster, memory %.2fx; texgrid octomap / plain: %.1fx faster\n",
              plain.seconds / vdb.seconds, vdb.peak_mib / plain.peak_mib, plain.seconds / oct.seconds);
  return 0;
}
