// Binary PLY and PCD reading: texgrid against PCL on the same ~2M colored points.
// Prints best-of-N wall times and the ratio PCL / texgrid (> 1: texgrid is faster).
#include <fmt/format.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>

#include "formats/pcd.hpp"
#include "formats/ply.hpp"

namespace {

using namespace texgrid;
namespace fs = std::filesystem;

formats::ColorCloud make_cloud(std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  std::uniform_int_distribution<int> c(0, 255);
  formats::ColorCloud cloud;
  cloud.points.reserve(n);
  cloud.colors.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.emplace_back(u(rng), u(rng), u(rng));
    cloud.colors.push_back({std::uint8_t(c(rng)), std::uint8_t(c(rng)), std::uint8_t(c(rng))});
  }
  return cloud;
}

/// Best wall time of `runs` calls [s]; `body` returns the number of points it read.
double best_seconds(int runs, std::size_t expected, const std::function<std::size_t()>& body) {
  double best = 1e30;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = body();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (n != expected) {
      fmt::print(stderr, "read {} points, expected {}\n", n, expected);
      std::exit(1);
    }
    best = std::min(best, s);
  }
  return best;
}

void row(const char* what, std::size_t n, double ours, double pcl) {
  fmt::print("{:<24} {:>10} {:>12.1f} {:>12.1f} {:>10.2f}x  ({:.1f} Mpts/s)\n", what, n, ours * 1e3, pcl * 1e3, pcl / ours,
             double(n) / ours * 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 2'000'000;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 3;
  const fs::path dir = fs::temp_directory_path() / fmt::format("texgrid_ply_bench_{}", ::getpid());
  fs::create_directories(dir);
  const formats::ColorCloud cloud = make_cloud(n);
  const fs::path ply = dir / "cloud.ply", pcd = dir / "cloud.pcd";
  if (!formats::write_ply(ply, cloud).ok() || !formats::write_pcd(pcd, cloud).ok()) {
    fmt::print(stderr, "cannot write the test clouds in {}\n", dir.string());
    return 1;
  }
  fmt::print("{} colored points, best of {} runs, files in {}\n", n, runs, dir.string());
  fmt::print("{:<24} {:>10} {:>12} {:>12} {:>11}\n", "read", "points", "texgrid ms", "PCL ms", "PCL/ours");

  const double ply_ours = best_seconds(runs, n, [&] { return formats::read_ply(ply).value().cloud.size(); });
  const double ply_pcl = best_seconds(runs, n, [&] {
    pcl::PointCloud<pcl::PointXYZRGB> c;
    return pcl::io::loadPLYFile(ply.string(), c) == 0 ? c.size() : 0;
  });
  row("PLY binary_little_endian", n, ply_ours, ply_pcl);

  const double pcd_ours = best_seconds(runs, n, [&] { return formats::read_pcd(pcd).value().cloud.size(); });
  const double pcd_pcl = best_seconds(runs, n, [&] {
    pcl::PointCloud<pcl::PointXYZRGBA> c;
    return pcl::io::loadPCDFile(pcd.string(), c) == 0 ? c.size() : 0;
  });
  row("PCD binary", n, pcd_ours, pcd_pcl);
  fs::remove_all(dir);
  return 0;
}
