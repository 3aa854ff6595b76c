#pragma once
// The scans the grid benchmarks insert: the simulated lab at `texgrid simulate`'s small and demo
// presets (true poses), and the real SUN3D study-room frames (../shared/data, Xtion RGB-D with
// ground-truth poses) through texgrid's RGB-D ingest.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench/grid_insert_bench_octomap.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "testing/data_paths.hpp"
#include "testing/register_lab.hpp"

namespace texgrid::bench {

struct GridInput {
  std::string name;
  std::vector<Scan> scans;
  double resolution = 0.05;  ///< [m]
  double max_range = 8.0;    ///< [m]
  std::size_t points() const {
    std::size_t n = 0;
    for (const Scan& s : scans) n += s.cloud.size();
    return n;
  }
};

/// "small" (3 stations at 0.6 deg) or "demo" (9 at 0.3 deg), simulator seed 1, true poses.
inline GridInput lab_input(const std::string& preset) {
  GridInput in{"lab_" + preset, {}, 0.05, 8.0};
  auto lab = test::simulated_lab(preset, {}, 1);
  for (std::size_t i = 0; i < lab.scans.size(); ++i) in.scans.push_back({std::move(lab.scans[i].cloud), lab.truth[i]});
  return in;
}

/// Every SUN3D frame with a pose (0, 1, 2, 116), 4 cm as the grid's real-data test; nullopt when absent.
inline std::optional<GridInput> sun3d_input() {
  const auto dir = texgrid::testing::real_data("sun3d_mit76_studyroom");
  if (!std::filesystem::exists(dir)) return std::nullopt;
  auto folder = formats::list_rgbd_folder(dir);
  if (!folder) return std::nullopt;
  GridInput in{"sun3d_studyroom", {}, 0.04, 8.0};
  for (const auto& files : folder->frames) {
    auto frame = formats::read_rgbd_frame(files);
    if (!frame) return std::nullopt;
    auto cloud = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    if (!cloud || !cloud->pose_known) continue;
    in.scans.push_back({std::move(cloud->cloud), cloud->T_world_camera});
  }
  if (in.scans.empty()) return std::nullopt;
  return in;
}

}  // namespace texgrid::bench
