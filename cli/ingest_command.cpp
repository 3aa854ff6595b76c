// texgrid ingest rgbd DIR -o SCANS.yaml [--depth-scale S] [--min-depth M] [--max-depth M] [--stride N]
//   [--voxel M]: a folder of color + 16-bit depth frames -> one colored PLY per frame + scans.yaml.
// texgrid ingest e57|ptx FILE -o SCANS.yaml [--voxel M]: one PLY per scan (cli/ingest_scans.cpp).
// texgrid ingest scans DIR -o SCANS.yaml: the point-cloud files of a folder, referenced where they
//   are, poses only where the files carry them (E57), for `register` to find the rest.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cli/bag_input.hpp"
#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/ingest_scans.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/cloud_io.hpp"
#include "formats/cloud_ops.hpp"
#include "formats/rgbd_frames.hpp"
#include "formats/scan_folder.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/register/rgbd_ingest.hpp"

namespace texgrid::cli {
namespace {
namespace fs = std::filesystem;

struct IngestOptions {
  std::string dir, out;
  pipeline::RgbdIngestConfig config;
  int stride = 1;
  double voxel_m = 0.0;
};

int run_ingest_rgbd(const IngestOptions& o, const GlobalOptions& global) {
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

int run_ingest_folder(const std::string& dir, const std::string& out, const GlobalOptions& global) {
  const fs::path out_dir = fs::absolute(out).parent_path();
  ProgressBar bar("reading " + dir, global.quiet);
  auto folder = formats::list_scan_folder(dir, out_dir, [&](double f) { bar.update(f); });
  bar.finish();
  if (!folder) return report(folder.error());
  std::vector<fs::path> inputs;
  for (const auto& f : folder->files) inputs.push_back(f.path);
  if (auto st = refuse_overwriting_inputs(out, inputs); !st) return report(st);
  for (const auto& f : folder->files) spdlog::debug("{}: {} points", f.path.string(), f.points);
  for (const auto& [file, why] : folder->skipped) spdlog::info("{}: skipped ({})", file.string(), why);
  std::size_t posed = 0;
  for (const auto& s : folder->set.scans) posed += s.pose_known ? 1 : 0;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return report(BadInput(fmt::format("{}: cannot create: {}", out_dir.string(), ec.message())));
  if (auto st = formats::write_scan_set(out, folder->set); !st) return report(st);
  spdlog::info("wrote {}: {} scans from {} files, {} with a pose{}", out, folder->set.scans.size(), folder->files.size(),
               posed, posed < folder->set.scans.size() ? " (texgrid register finds the others)" : "");
  return 0;
}

}  // namespace

Command add_ingest_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("ingest", describe_command("ingest"));
  sub->require_subcommand(1);
  auto* rgbd = sub->add_subcommand("rgbd", "Folder of color + 16-bit depth frames (SUN3D layout) -> scans.yaml");
  auto o = std::make_shared<IngestOptions>();
  rgbd->add_option("DIR", o->dir, "Folder with camera-intrinsics.txt and frame-N.{color,depth}.png [pose.txt]")->required();
  rgbd->add_option("-o,--output", o->out, "scans.yaml to write (clouds go to scans/ beside it)")->required();
  rgbd->add_option("--depth-scale", o->config.depth_scale, "Metres per depth unit (default 0.001: mm)")
      ->check(CLI::PositiveNumber);
  rgbd->add_option("--min-depth", o->config.min_depth_m, "Nearest depth kept [m] (default 0.1)")->check(CLI::NonNegativeNumber);
  rgbd->add_option("--max-depth", o->config.max_depth_m, "Farthest depth kept [m] (default 8)")->check(CLI::PositiveNumber);
  rgbd->add_option("--stride", o->stride, "Keep every N-th frame (default 1)")->check(CLI::PositiveNumber);
  rgbd->add_option("--voxel", o->voxel_m, "Voxel downsampling of each cloud [m] (default: none)")->check(CLI::PositiveNumber);
  auto scanner = std::make_shared<ScannerIngestOptions>();
  CLI::App* e57 = sub->add_subcommand("e57", "E57 file -> one cloud per /data3D scan, its E57 pose as the initial pose");
  CLI::App* ptx = sub->add_subcommand("ptx", "Leica PTX file -> one cloud per scan, its transform as the initial pose");
  for (CLI::App* command : {e57, ptx}) {
    command->add_option("FILE", scanner->file, "Scanner file")->required();
    command->add_option("-o,--output", scanner->out, "scans.yaml to write (clouds go to scans/ beside it)")->required();
    command->add_option("--voxel", scanner->voxel_m, "Voxel downsampling of each cloud [m] (default: none)")->check(CLI::PositiveNumber);
  }
  auto bag = std::make_shared<IngestRosbagOptions>();
  CLI::App* rosbag = sub->add_subcommand("rosbag", "ROS bag (rosbag2 folder, .db3, .mcap, ROS 1 .bag) -> robot log folder");
  rosbag->add_option("BAG", bag->bag, "rosbag2 folder (metadata.yaml) or .db3 / .mcap / .bag file")->required();
  rosbag->add_option("-o,--output", bag->out_dir, "Robot log folder to write (log.clf, images/, images.csv, groundtruth.tum)")->required();
  add_bag_options(rosbag, bag->config, /*with_image=*/true);
  auto folder = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* scans = sub->add_subcommand(
      "scans", "Folder of point-cloud files (any format texgrid reads) -> scans.yaml, poses only where the files carry them");
  scans->add_option("DIR", folder->first, "Folder of scans (.ply .pcd .xyz .txt .pts .csv .e57 .las .ptx); ids from the file names")
      ->required();
  scans->add_option("-o,--output", folder->second, "scans.yaml to write (it references the files where they are)")->required();
  return {sub, [o, scanner, bag, e57, ptx, rosbag, scans, folder, &global] {
            if (rosbag->parsed()) return run_ingest_rosbag(*bag, global);
            if (scans->parsed()) return run_ingest_folder(folder->first, folder->second, global);
            if (e57->parsed()) return run_ingest_e57(*scanner, global);
            if (ptx->parsed()) return run_ingest_ptx(*scanner, global);
            return run_ingest_rgbd(*o, global);
          }};
}

}  // namespace texgrid::cli
