// texgrid info FILE [--json]: what is in a point-cloud file.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <iostream>

#include "cli/command.hpp"
#include "cli/progress.hpp"
#include "formats/cloud_io.hpp"

namespace texgrid::cli {

Command add_info_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("info", "Format, point count, fields, color, bounds and centroid of a cloud");
  struct Options {
    std::string file;
    bool json = false;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("FILE", opts->file, "Point cloud (.ply .pcd .xyz .txt .pts .csv)")->required();
  sub->add_flag("--json", opts->json, "Print one JSON object on stdout");
  return {sub, [opts, &global] {
            ProgressBar bar("reading " + opts->file, global.quiet || opts->json);
            auto read = formats::read_cloud(opts->file, [&](double f) { bar.update(f); });
            bar.finish();
            if (!read) return report(read.error());
            const auto& cloud = read->cloud;
            const auto& info = read->info;
            const auto bounds = formats::compute_bounds(cloud);
            const auto c = formats::compute_centroid(cloud);
            nlohmann::json j;
            j["file"] = opts->file;
            j["format"] = info.format;
            j["points"] = cloud.size();
            j["declared_points"] = info.declared_points;
            j["dropped_nonfinite"] = info.dropped_nonfinite;
            j["fields"] = info.fields;
            j["has_color"] = cloud.has_colors();
            j["has_normals"] = cloud.has_normals();
            j["has_intensity"] = cloud.has_intensity();
            j["width"] = info.width;
            j["height"] = info.height;
            if (!bounds.empty) {
              j["bounds"] = {{"min", {bounds.min.x(), bounds.min.y(), bounds.min.z()}},
                             {"max", {bounds.max.x(), bounds.max.y(), bounds.max.z()}}};
              j["centroid"] = {c.x(), c.y(), c.z()};
            }
            if (opts->json) {
              std::cout << j.dump() << "\n";
              return 0;
            }
            std::cout << fmt::format("file:      {}\nformat:    {}\npoints:    {}", opts->file, info.format, cloud.size());
            if (info.dropped_nonfinite > 0) std::cout << fmt::format(" ({} non-finite dropped)", info.dropped_nonfinite);
            std::cout << fmt::format("\nfields:    {}\ncolor:     {}\n", fmt::join(info.fields, " "),
                                     cloud.has_colors() ? "yes" : "no");
            if (info.height > 1) std::cout << fmt::format("organized: {} x {}\n", info.width, info.height);
            if (!bounds.empty) {
              std::cout << fmt::format("bounds:    [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}]\n",
                                       bounds.min.x(), bounds.min.y(), bounds.min.z(), bounds.max.x(),
                                       bounds.max.y(), bounds.max.z());
              std::cout << fmt::format("centroid:  [{:.3f}, {:.3f}, {:.3f}]\n", c.x(), c.y(), c.z());
            }
            return 0;
          }};
}

}  // namespace texgrid::cli
