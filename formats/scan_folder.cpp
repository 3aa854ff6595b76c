// list_scan_folder: every point-cloud file of a folder, one scans.yaml entry per scan.
#include "formats/scan_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "formats/color_cloud.hpp"
#include "formats/e57.hpp"

namespace texgrid::formats {
namespace fs = std::filesystem;
namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// A file-name-safe id, unique among `taken`.
std::string unique_id(const std::string& name, std::set<std::string>& taken) {
  std::string id;
  for (const char c : name) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  if (id.empty()) id = "scan";
  const std::string base = id;
  for (std::size_t n = 2; !taken.insert(id).second; ++n) id = fmt::format("{}_{}", base, n);
  return id;
}

}  // namespace

bool is_cloud_file(const fs::path& path) {
  static const std::set<std::string> kReadable = {".ply", ".pcd", ".xyz", ".txt", ".pts", ".csv", ".e57", ".las", ".ptx"};
  return kReadable.count(lower_extension(path)) > 0;
}

Result<ScanFolder> list_scan_folder(const fs::path& dir, const fs::path& base_dir, const ProgressFn& progress) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return BadInput(fmt::format("{}: not a folder", dir.string()));
  ScanFolder out;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    if (is_cloud_file(it->path())) files.push_back(it->path());
    else out.skipped.push_back({it->path(), "not a point-cloud extension"});
  }
  if (ec) return BadInput(fmt::format("{}: cannot list: {}", dir.string(), ec.message()));
  std::sort(files.begin(), files.end());
  if (files.empty())
    return BadInput(fmt::format("{}: no point-cloud files (.ply .pcd .xyz .txt .pts .csv .e57 .las .ptx)", dir.string()));
  out.set.base_dir = base_dir;
  const fs::path base = fs::absolute(base_dir);
  std::set<std::string> ids;
  bool origin_chosen = false;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const fs::path& path = files[f];
    const fs::path relative = fs::proximate(fs::absolute(path), base);
    const std::string stem = path.stem().string();
    if (lower_extension(path) == ".e57") {
      auto info = read_e57_info(path);
      if (!info) return info.error();
      if (info->scans.empty()) return BadInput(fmt::format("{}: holds no scans (/data3D is empty)", path.string()));
      std::size_t points = 0;
      for (std::size_t k = 0; k < info->scans.size(); ++k) {
        const auto& scan = info->scans[k];
        points += scan.declared_points;
        ScanEntry e;
        const std::string name = scan.name.empty() ? fmt::format("{:02d}", k) : scan.name;
        e.id = unique_id(info->scans.size() == 1 ? stem : stem + "_" + name, ids);
        e.file = relative;
        e.scan = k;
        e.pose_known = scan.has_pose;
        if (scan.has_pose) {
          if (!origin_chosen) {
            out.set.origin = choose_local_origin(scan.T_file_scan.translation(), scan.T_file_scan.translation());
            origin_chosen = true;
          }
          e.T_world_scanner = Eigen::Translation3d(-out.set.origin) * scan.T_file_scan;
        }
        out.set.scans.push_back(std::move(e));
      }
      out.files.push_back({path, points});
    } else {
      auto read = read_cloud(path);
      const std::string ext = lower_extension(path);
      if (!read && (ext == ".txt" || ext == ".csv")) {
        out.skipped.push_back({path, read.error().message});
        continue;
      }
      if (!read) return read.error();
      if (read->cloud.empty()) return BadInput(fmt::format("{}: holds no points", path.string()));
      ScanEntry e;
      e.id = unique_id(stem, ids);
      e.file = relative;
      e.pose_known = false;
      out.set.scans.push_back(std::move(e));
      out.files.push_back({path, read->cloud.size()});
    }
    if (progress) progress(static_cast<double>(f + 1) / static_cast<double>(files.size()));
  }
  std::sort(out.skipped.begin(), out.skipped.end());
  if (out.set.scans.empty())
    return BadInput(fmt::format("{}: no file reads as a point cloud ({} skipped, the first: {})", dir.string(),
                                out.skipped.size(), out.skipped.front().second));
  return out;
}

}  // namespace texgrid::formats
