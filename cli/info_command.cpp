// texgrid info FILE [--json]: what is in a point-cloud file (and, for E57, LAS and PTX, its scans,
// images or header).
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <iostream>

#include "cli/bag_input.hpp"
#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/progress.hpp"
#include "cli/scanner_info.hpp"
#include "formats/cloud_io.hpp"

namespace texgrid::cli {

Command add_info_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("info", describe_command("info"));
  struct Options {
    std::string file;
    bool json = false;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("FILE", opts->file, "Point cloud (.ply .pcd .xyz .txt .pts .csv .e57 .las .ptx), or a ROS bag (rosbag2 folder, .db3, .mcap, .bag)")->required();
  sub->add_flag("--json", opts->json, "Print one JSON object on stdout");
  return {sub, [opts, &global] {
            if (is_bag_path(opts->file)) return run_bag_info(opts->file, opts->json);
            ProgressBar bar("reading " + opts->file, global.quiet || opts->json);
            auto read = formats::read_cloud(opts->file, [&](double f) { bar.update(f); });
            bar.finish();
            if (!read) return report(read.error());
            const auto& cloud = read->cloud;
            const auto& info = read->info;
            const auto bounds = formats::compute_bounds(cloud);
            // bounds and centroid in the file's coordinates: the local origin added back
            const Eigen::Vector3d lo = cloud.origin + bounds.min.cast<double>(), hi = cloud.origin + bounds.max.cast<double>();
            const Eigen::Vector3d c = cloud.origin + formats::compute_centroid(cloud).cast<double>();
            nlohmann::json j;
            j["file"] = opts->file;
            j["format"] = info.format;
            j["points"] = cloud.size();
            j["declared_points"] = info.declared_points;
            j["dropped_nonfinite"] = info.dropped_nonfinite;
            j["dropped_invalid"] = info.dropped_invalid;
            j["fields"] = info.fields;
            j["has_color"] = cloud.has_colors();
            j["has_normals"] = cloud.has_normals();
            j["has_intensity"] = cloud.has_intensity();
            j["width"] = info.width;
            j["height"] = info.height;
            j["origin"] = {cloud.origin.x(), cloud.origin.y(), cloud.origin.z()};
            if (!bounds.empty) {
              j["bounds"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
              j["centroid"] = {c.x(), c.y(), c.z()};
            }
            if (auto st = add_scanner_details(opts->file, j); !st) return report(st);
            if (opts->json) {
              std::cout << j.dump() << "\n";
              return 0;
            }
            std::cout << fmt::format("file:      {}\nformat:    {}\npoints:    {}", opts->file, info.format, cloud.size());
            if (info.dropped_nonfinite > 0) std::cout << fmt::format(" ({} non-finite dropped)", info.dropped_nonfinite);
            if (info.dropped_invalid > 0) std::cout << fmt::format(" ({} invalid or without return dropped)", info.dropped_invalid);
            std::cout << fmt::format("\nfields:    {}\ncolor:     {}\n", fmt::join(info.fields, " "),
                                     cloud.has_colors() ? "yes" : "no");
            if (info.height > 1) std::cout << fmt::format("organized: {} x {}\n", info.width, info.height);
            if (!cloud.origin.isZero())
              std::cout << fmt::format("origin:    [{:.3f}, {:.3f}, {:.3f}] (points are read relative to it)\n",
                                       cloud.origin.x(), cloud.origin.y(), cloud.origin.z());
            if (!bounds.empty) {
              std::cout << fmt::format("bounds:    [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}]\n", lo.x(), lo.y(),
                                       lo.z(), hi.x(), hi.y(), hi.z());
              std::cout << fmt::format("centroid:  [{:.3f}, {:.3f}, {:.3f}]\n", c.x(), c.y(), c.z());
            }
            std::cout << scanner_details_text(j);
            return 0;
          }};
}

}  // namespace texgrid::cli
