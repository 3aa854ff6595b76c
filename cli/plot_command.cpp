// texgrid plot: several trajectories in one picture -- every sensor's estimate over the floor map
// with ground truth (the seed paper's Figs. 4 and 6), and their X-Y error over time.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "formats/trajectory.hpp"
#include "localize/eval/charts.hpp"
#include "localize/eval/disagreement.hpp"
#include "localize/eval/plots.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

namespace {

/// The paper's colors where it has them: camera red, laser blue (dead reckoning gray, truth green).
cv::Scalar color_for(const std::string& name, std::size_t index) {
  static const std::map<std::string, cv::Scalar> known = {
      {"truth", {0, 160, 0}},   {"dead_reckoning", {150, 150, 150}}, {"laser", {200, 90, 0}},
      {"camera", {0, 0, 220}},  {"floorline", {0, 140, 255}}};
  for (const auto& [key, color] : known)
    if (name.find(key) != std::string::npos) return color;
  static const cv::Scalar cycle[] = {{150, 0, 150}, {120, 120, 0}, {60, 60, 60}, {0, 90, 160}};
  return cycle[index % 4];
}

struct NamedPath {
  std::string name;
  formats::Trajectory trajectory;
};

Result<NamedPath> read_named(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    return Error{ErrorCode::kUsage, fmt::format("--path '{}': expected NAME=FILE.tum", spec)};
  auto t = formats::read_tum(spec.substr(eq + 1));
  if (!t) return t.error();
  return NamedPath{spec.substr(0, eq), std::move(*t)};
}

}  // namespace

Command add_plot_command(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* sub = app.add_subcommand("plot", describe_command("plot"));
  struct Options {
    std::string map, truth, reference, out, errors;
    std::vector<std::string> paths;
    localize::EvalConfig eval;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("--path", opts->paths, "NAME=FILE.tum, one per trajectory (repeatable)")->required();
  sub->add_option("--truth", opts->truth, "Ground truth (TUM), drawn in green and the default error reference");
  sub->add_option("--reference", opts->reference, "Measure errors against this --path NAME instead of the truth");
  sub->add_option("--map", opts->map, "Floor map folder (floor.yaml) or map_server YAML, for -o");
  sub->add_option("-o,--output", opts->out, "PNG: every trajectory over the map (needs --map)");
  sub->add_option("--errors", opts->errors, "PNG: X-Y distance of each trajectory to the reference over time");
  sub->add_option("--max-dt", opts->eval.max_dt, "Association tolerance [s]")->capture_default_str();
  return {sub, [opts] {
            if (opts->out.empty() && opts->errors.empty())
              return report(Error{ErrorCode::kUsage, "plot: nothing to draw: give -o (with --map) and/or --errors"});
            if (!opts->out.empty() && opts->map.empty())
              return report(Error{ErrorCode::kUsage, "plot: -o draws over the floor map: give --map"});
            std::vector<NamedPath> paths;
            for (const auto& spec : opts->paths) {
              auto p = read_named(spec);
              if (!p) return report(p.error());
              paths.push_back(std::move(*p));
            }
            std::optional<formats::Trajectory> truth;
            if (!opts->truth.empty()) {
              auto t = formats::read_tum(opts->truth);
              if (!t) return report(t.error());
              truth = std::move(*t);
            }
            std::vector<fs::path> inputs = {opts->truth};
            for (const auto& spec : opts->paths) inputs.push_back(spec.substr(spec.find('=') + 1));
            if (!opts->map.empty())
              for (const auto& f : floor_map_files(opts->map)) inputs.push_back(f);
            for (const auto& [flag, out] : {std::pair{"-o", &opts->out}, std::pair{"--errors", &opts->errors}})
              if (auto st = refuse_overwriting_inputs(*out, inputs, flag); !st) return report(st);
            if (!opts->out.empty()) {
              auto map = formats::read_map_server(formats::floor_yaml(opts->map));
              if (!map) return report(map.error());
              std::vector<localize::PlotPath> drawn;
              if (truth) drawn.push_back({"ground truth", &*truth, color_for("truth", 0)});
              for (std::size_t i = 0; i < paths.size(); ++i)
                drawn.push_back({paths[i].name, &paths[i].trajectory, color_for(paths[i].name, i)});
              if (auto st = localize::write_png(opts->out, localize::plot_trajectories(*map, drawn)); !st) return report(st);
            }
            if (!opts->errors.empty()) {
              const formats::Trajectory* ref = truth ? &*truth : nullptr;
              std::string ref_name = "ground truth";
              if (!opts->reference.empty()) {
                ref = nullptr;
                for (const auto& p : paths)
                  if (p.name == opts->reference) ref = &p.trajectory;
                if (ref == nullptr)
                  return report(Error{ErrorCode::kUsage, fmt::format("--reference {}: no --path has that name", opts->reference)});
                ref_name = opts->reference;
              }
              if (ref == nullptr) return report(Error{ErrorCode::kUsage, "plot --errors: give --truth or --reference"});
              double t0 = std::numeric_limits<double>::infinity();
              for (const auto& p : *ref) t0 = std::min(t0, p.t);
              std::vector<localize::ChartSeries> series;
              for (std::size_t i = 0; i < paths.size(); ++i) {
                if (paths[i].name == opts->reference) continue;
                localize::ChartSeries s{paths[i].name, {}, {}, {}, color_for(paths[i].name, i), false};
                const auto d = localize::xy_disagreement(paths[i].trajectory, *ref, opts->eval);
                for (const auto& p : d) s.x.push_back(p.t - t0), s.y.push_back(p.xy);
                series.push_back(std::move(s));
              }
              const auto chart = localize::plot_chart(
                  series, {fmt::format("X-Y distance to {}", ref_name), "time since start [s]", "[m]"});
              if (auto st = localize::write_png(opts->errors, chart); !st) return report(st);
            }
            return 0;
          }};
}

}  // namespace texgrid::cli
