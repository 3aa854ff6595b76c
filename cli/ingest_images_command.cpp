// texgrid-ingest-images: `texgrid ingest`'s image modes, rgbd (color + depth frames -> clouds) and
// rosbag (a bag -> a robot log folder with its camera images), run here with OpenCV's image codecs
// and PCL; texgrid-ingest hands them here. The point-cloud modes run here too when asked.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cli/ingest_modes.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/cloud_io.hpp"
#include "formats/cloud_ops.hpp"
#include "formats/rgbd_frames.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/register/rgbd_ingest.hpp"

namespace texgrid::cli {
namespace {
namespace fs = std::filesystem;

int run_ingest_rgbd(const IngestRgbdOptions& o, const GlobalOptions& global) {
  auto folder = formats::list_rgbd_folder(o.dir, o.stride);
  if (!folder) return report(folder.error());
  const fs::path out_dir = fs::absolute(o.out).parent_path();
  const fs::path scan_dir = out_dir / "scans";
  std::vector<fs::path> inputs = {folder->dir / "camera-intrinsics.txt"};
  for (const auto& f : folder->frames) {
    inputs.push_back(f.depth);
    if (f.color) inputs.push_back(*f.color);
    if (f.pose) inputs.push_back(*f.pose);
  }
  const std::string written[] = {fs::path(o.out).filename().string(), "scans/*.ply"};
  if (auto st = refuse_overwriting_inputs_in(out_dir, written, inputs); !st) return report(st);
  std::error_code ec;
  fs::create_directories(scan_dir, ec);
  if (ec) return report(BadInput(fmt::format("{}: cannot create: {}", scan_dir.string(), ec.message())));
  formats::ScanSet set;
  set.base_dir = out_dir;
  std::size_t unknown_poses = 0;
  ProgressBar bar(fmt::format("ingesting {} frames", folder->frames.size()), global.quiet);
  for (std::size_t k = 0; k < folder->frames.size(); ++k) {
    auto frame = formats::read_rgbd_frame(folder->frames[k]);
    if (!frame) return report(frame.error());
    auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, o.config);
    if (!scan) return report(scan.error());
    formats::ColorCloud cloud = o.voxel_m > 0.0 ? formats::voxel_downsample(scan->cloud, o.voxel_m) : scan->cloud;
    const fs::path file = fs::path("scans") / (frame->name + ".ply");
    if (auto st = formats::write_cloud(out_dir / file, cloud); !st) return report(st);
    set.scans.push_back({frame->name, file, scan->T_world_camera});
    unknown_poses += scan->pose_known ? 0 : 1;
    spdlog::debug("{}: {} points ({} invalid depth, {} out of range)", frame->name, cloud.size(),
                  scan->invalid_pixels, scan->out_of_range);
    bar.update(static_cast<double>(k + 1) / static_cast<double>(folder->frames.size()));
  }
  bar.finish();
  if (unknown_poses > 0)
    spdlog::warn("{} of {} frames have no pose file: identity written (register them)", unknown_poses, set.scans.size());
  if (auto st = formats::write_scan_set(o.out, set); !st) return report(st);
  spdlog::info("wrote {} ({} scans in {})", o.out, set.scans.size(), scan_dir.string());
  return 0;
}

}  // namespace

Command add_ingest_command(CLI::App& app, const GlobalOptions& global) {
  return add_ingest_modes(app, global, {run_ingest_rgbd, run_ingest_rosbag});
}

}  // namespace texgrid::cli
