// `texgrid ingest`'s options and modes, shared by texgrid-ingest (cli/ingest_command.cpp) and
// texgrid-ingest-images (cli/ingest_images_command.cpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cli/command_table.hpp"
#include "cli/ingest_modes.hpp"
#include "cli/ingest_scans.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/scan_folder.hpp"
#include "formats/scan_set.hpp"

namespace texgrid::cli {
namespace {
namespace fs = std::filesystem;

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

Command add_ingest_modes(CLI::App& app, const GlobalOptions& global, IngestImageModes images) {
  auto* sub = app.add_subcommand("ingest", describe_command("ingest"));
  sub->require_subcommand(1);
  auto* rgbd = sub->add_subcommand("rgbd", "Folder of color + 16-bit depth frames (SUN3D layout) -> scans.yaml");
  auto o = std::make_shared<IngestRgbdOptions>();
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
  return {sub, [o, scanner, bag, e57, ptx, rosbag, scans, folder, images, &global] {
            if (rosbag->parsed()) return images.rosbag(*bag, global);
            if (scans->parsed()) return run_ingest_folder(folder->first, folder->second, global);
            if (e57->parsed()) return run_ingest_e57(*scanner, global);
            if (ptx->parsed()) return run_ingest_ptx(*scanner, global);
            return images.rgbd(*o, global);
          }};
}

}  // namespace texgrid::cli
