// texgrid convert IN OUT [--voxel M] [--crop xmin,ymin,zmin,xmax,ymax,zmax]: any reader to any writer.
// E57 to E57 without --crop/--voxel copies scan by scan (poses and grids kept); an organized
// cloud written as E57 keeps its rows and columns.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/cloud_io.hpp"
#include "formats/cloud_ops.hpp"
#include "formats/e57.hpp"

namespace texgrid::cli {
namespace {

struct ConvertOptions {
  std::string in, out;
  double voxel_m = 0.0;
  std::vector<double> crop;
};

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

/// Every scan of an E57 file into a new one, each with its pose and grid.
int copy_e57_scans(const ConvertOptions& o, bool quiet) {
  auto info = formats::read_e57_info(o.in);
  if (!info) return report(info.error());
  std::vector<formats::E57ScanRead> scans;
  for (std::size_t k = 0; k < info->scans.size(); ++k) {
    ProgressBar bar(fmt::format("reading scan {}/{}", k + 1, info->scans.size()), quiet);
    auto s = formats::read_e57_scan(o.in, k, [&](double f) { bar.update(f); });
    bar.finish();
    if (!s) return report(s.error());
    scans.push_back(std::move(s).value());
  }
  std::vector<formats::E57WriteScan> out;
  std::size_t points = 0;
  for (const auto& s : scans) {
    const bool grid = !s.read.grid.empty();
    out.push_back({s.scan.name, &s.read.cloud, s.scan.T_file_scan, grid ? s.scan.rows : 0, grid ? s.scan.columns : 0,
                   grid ? &s.read.grid : nullptr});
    points += s.read.cloud.size();
  }
  ProgressBar bar("writing " + o.out, quiet);
  if (auto st = formats::write_e57(o.out, out, {}, [&](double f) { bar.update(f); }); !st) return report(st);
  bar.finish();
  spdlog::info("{} -> {}: {} scans, {} points", o.in, o.out, scans.size(), points);
  return 0;
}

Status write_output(const ConvertOptions& o, const formats::ColorCloud& cloud, const formats::CloudRead& read, bool keep_grid,
                    const formats::ProgressFn& progress) {
  const std::string ext = extension(o.out);
  if (!cloud.origin.isZero() && (ext == ".pcd" || ext == ".xyz"))
    spdlog::warn("{} cannot record the local origin [{:.3f}, {:.3f}, {:.3f}]: points are written relative to it "
                 "(PLY, E57 and LAS keep it)", o.out, cloud.origin.x(), cloud.origin.y(), cloud.origin.z());
  if (keep_grid && ext == ".e57") {  // an organized scan keeps its rows and columns
    const formats::E57WriteScan scan{std::filesystem::path(o.out).stem().string(), &cloud, formats::Pose3::Identity(),
                                     read.info.height, read.info.width, &read.grid};
    return formats::write_e57(o.out, {scan}, {}, progress);
  }
  return formats::write_cloud(o.out, cloud, progress);
}

int run_convert(const ConvertOptions& o, const GlobalOptions& global) {
  const std::filesystem::path inputs[] = {o.in};
  if (auto st = refuse_overwriting_inputs(o.out, inputs, "OUT"); !st) return report(st);
  const auto& c = o.crop;
  if (!c.empty() && (c[0] > c[3] || c[1] > c[4] || c[2] > c[5]))
    return report({ErrorCode::kUsage, "--crop: min must not exceed max (xmin,ymin,zmin,xmax,ymax,zmax)"});
  const bool whole = c.empty() && o.voxel_m <= 0.0;
  if (whole && extension(o.in) == ".e57" && extension(o.out) == ".e57") return copy_e57_scans(o, global.quiet);
  formats::CloudRead read = [&] {
    ProgressBar bar("reading " + o.in, global.quiet);
    auto r = formats::read_cloud(o.in, [&](double f) { bar.update(f); });
    return r ? std::move(r).value() : formats::CloudRead{};
  }();
  // read again only to get the error: cheap, since it fails at the same place
  if (read.info.format.empty()) return report(formats::read_cloud(o.in).error());
  formats::ColorCloud cloud = std::move(read.cloud);
  const std::size_t n_in = cloud.size();
  if (!c.empty()) {  // the box is in the file's coordinates
    const Eigen::Vector3d lo = Eigen::Vector3d(c[0], c[1], c[2]) - cloud.origin, hi = Eigen::Vector3d(c[3], c[4], c[5]) - cloud.origin;
    cloud = formats::crop(cloud, lo.cast<float>(), hi.cast<float>());
  }
  if (o.voxel_m > 0.0) cloud = formats::voxel_downsample(cloud, o.voxel_m);
  ProgressBar bar("writing " + o.out, global.quiet);
  if (auto st = write_output(o, cloud, read, whole && !read.grid.empty(), [&](double f) { bar.update(f); }); !st) return report(st);
  bar.finish();
  spdlog::info("{} -> {}: {} points in, {} out", o.in, o.out, n_in, cloud.size());
  return 0;
}

}  // namespace

Command add_convert_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("convert", describe_command("convert"));
  auto opts = std::make_shared<ConvertOptions>();
  sub->add_option("IN", opts->in, "Input cloud (.ply .pcd .xyz .txt .pts .csv .e57 .las .ptx)")->required();
  sub->add_option("OUT", opts->out, "Output cloud (.ply .pcd .xyz .e57 .las), format by extension")->required();
  sub->add_option("--voxel", opts->voxel_m, "Voxel downsampling edge [m], mean color per voxel")
      ->check(CLI::PositiveNumber);
  sub->add_option("--crop", opts->crop, "Keep points in the box xmin,ymin,zmin,xmax,ymax,zmax [m, the file's coordinates]")
      ->delimiter(',')
      ->expected(6);
  return {sub, [opts, &global] { return run_convert(*opts, global); }};
}

}  // namespace texgrid::cli
