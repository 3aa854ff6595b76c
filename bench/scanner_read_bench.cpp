// Scanner formats against texgrid's binary PLY reader on the same ~2M colored points with
// intensity, written by texgrid's own writers: E57 (single-precision floats, and 0.1 mm scaled
// integers: 19-21-bit fields across packets), LAS 1.4 format 7, binary PLY. One thread each (the
// readers are single-threaded). Prints best-of-N wall and CPU times, points/s and the ratio of
// each format's speed to PLY's (target: E57 at least 0.5).
//   build/bench/scanner_read_bench [POINTS] [RUNS]
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <random>

#include "formats/cloud_io.hpp"
#include "formats/e57.hpp"
#include "formats/las.hpp"
#include "formats/ply.hpp"

namespace {

using namespace texgrid;
namespace fs = std::filesystem;

/// A terrestrial-scan-like cloud: points on a 40 m sphere shell around the scanner, colored.
formats::ColorCloud make_cloud(std::size_t n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(2.0, 40.0);
  std::uniform_int_distribution<int> c(0, 255);
  formats::ColorCloud cloud;
  cloud.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d d(u(rng), u(rng), 0.5 * u(rng));
    cloud.points.push_back((d.normalized() * r(rng)).cast<float>());
    cloud.colors.push_back({std::uint8_t(c(rng)), std::uint8_t(c(rng)), std::uint8_t(c(rng))});
    cloud.intensity.push_back(float(c(rng)));
  }
  return cloud;
}

struct Timing {
  double wall = 1e30, cpu = 1e30;
};

Timing best(int runs, std::size_t expected, const std::function<std::size_t()>& body) {
  Timing t;
  for (int i = 0; i < runs; ++i) {
    const auto w0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const std::size_t n = body();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    if (n != expected) {
      fmt::print(stderr, "read {} points, expected {}\n", n, expected);
      std::exit(1);
    }
    t.wall = std::min(t.wall, wall);
    t.cpu = std::min(t.cpu, cpu);
  }
  return t;
}

std::size_t read_points(const fs::path& file) {
  auto r = formats::read_cloud(file);
  if (!r) {
    fmt::print(stderr, "{}\n", r.error().message);
    std::exit(1);
  }
  return r->cloud.size();
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 2'000'000;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
  const fs::path dir = fs::temp_directory_path() / fmt::format("texgrid_scanner_bench_{}", ::getpid());
  fs::create_directories(dir);
  const formats::ColorCloud cloud = make_cloud(n);
  formats::E57WriteOptions integers;
  integers.integer_step_m = 1e-4;
  const fs::path ply = dir / "cloud.ply", e57 = dir / "cloud.e57", e57i = dir / "cloud_int.e57", las = dir / "cloud.las";
  if (!formats::write_ply(ply, cloud).ok() || !formats::write_e57(e57, cloud).ok() ||
      !formats::write_e57(e57i, {formats::E57WriteScan{"int", &cloud}}, integers).ok() || !formats::write_las(las, cloud).ok()) {
    fmt::print(stderr, "cannot write the test files in {}\n", dir.string());
    return 1;
  }
  fmt::print("{} points (xyz, rgb, intensity), best of {} runs, 1 thread, files in {}\n", n, runs, dir.string());
  fmt::print("{:<34} {:>9} {:>9} {:>9} {:>10} {:>9}\n", "read", "MiB", "wall ms", "cpu ms", "Mpoints/s", "vs PLY");
  const Timing base = best(runs, n, [&] { return read_points(ply); });
  const auto row = [&](const char* what, const fs::path& file, const Timing& t) {
    fmt::print("{:<34} {:>9.1f} {:>9.1f} {:>9.1f} {:>10.2f} {:>8.2f}x\n", what, double(fs::file_size(file)) / 1048576.0, t.wall * 1e3,
               t.cpu * 1e3, double(n) / t.wall * 1e-6, base.wall / t.wall);
  };
  row("PLY binary_little_endian", ply, base);
  row("E57 float32 xyz, 8-bit rgb", e57, best(runs, n, [&] { return read_points(e57); }));
  row("E57 scaled int 0.1 mm, 8-bit rgb", e57i, best(runs, n, [&] { return read_points(e57i); }));
  row("LAS 1.4 point format 7", las, best(runs, n, [&] { return read_points(las); }));
  fs::remove_all(dir);
  return 0;
}
