// texgrid disagreement RUN... : the seed paper's Fig. 3 -- for each particle count, the X-Y
// disagreement between a sensor's runs and the reference's runs (every seed against every seed),
// from the folders `texgrid localize` wrote.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "formats/trajectory.hpp"
#include "localize/eval/charts.hpp"
#include "localize/eval/disagreement.hpp"
#include "localize/eval/plots.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

namespace {

/// A localize output folder: summary.json says the sensor, seed and particle count.
Result<localize::SweepRun> read_run(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  std::ifstream in(summary);
  if (!in) return BadInput(fmt::format("{}: cannot read (not a `texgrid localize` output folder?)", summary.string()));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return BadInput(fmt::format("{}: not JSON: {}", summary.string(), e.what()));
  }
  localize::SweepRun run;
  try {
    run.sensor = j.at("sensor").get<std::string>();
    run.seed = j.at("seed").get<std::uint64_t>();
    run.particles = j.contains("particles_requested") ? j["particles_requested"].get<int>()
                                                      : j.at("particles").at(0).get<int>();
  } catch (const nlohmann::json::exception& e) {
    return BadInput(fmt::format("{}: field missing or of the wrong type: {}", summary.string(), e.what()));
  }
  auto t = formats::read_tum(dir / "trajectory_best.tum");
  if (!t) return t.error();
  run.trajectory = std::move(*t);
  return run;
}

cv::Mat fig3_chart(const std::vector<std::pair<std::string, std::vector<localize::DisagreementStats>>>& results,
                   const std::string& reference) {
  std::vector<localize::ChartSeries> series;
  // (max, mean) colours per sensor; the first pair is the paper's: red max, blue mean.
  const std::pair<cv::Scalar, cv::Scalar> colors[] = {
      {{40, 40, 210}, {200, 90, 0}}, {{0, 140, 255}, {150, 0, 150}}, {{60, 60, 60}, {0, 150, 0}}};
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& [sensor, stats] = results[k];
    localize::ChartSeries max{sensor + " max", {}, {}, {}, colors[k % 3].first, true};
    localize::ChartSeries mean{sensor + " mean +- 1 sd", {}, {}, {}, colors[k % 3].second, true};
    for (const auto& s : stats) {
      max.x.push_back(s.particles), max.y.push_back(s.max_xy);
      mean.x.push_back(s.particles), mean.y.push_back(s.mean_xy), mean.y_error.push_back(s.stddev_xy);
    }
    series.push_back(std::move(max));
    series.push_back(std::move(mean));
  }
  return localize::plot_chart(series, {fmt::format("X-Y disagreement with {} (seed paper, Fig. 3)", reference),
                                       "particles", "[m]"});
}

}  // namespace

Command add_disagreement_command(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* sub = app.add_subcommand("disagreement", describe_command("disagreement"));
  struct Options {
    std::vector<std::string> runs;
    std::vector<std::string> sensors = {"camera"};
    std::string reference = "laser";
    std::string out;
    bool json = false;
    localize::EvalConfig eval;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("RUN", opts->runs, "`texgrid localize` output folders (any sensors, particle counts, seeds)")->required();
  sub->add_option("--sensor", opts->sensors, "Sensors compared with the reference")->delimiter(',')->capture_default_str();
  sub->add_option("--reference", opts->reference, "The reference sensor")->capture_default_str();
  sub->add_option("-o,--output", opts->out, "PNG chart: max and mean (+- 1 sd) against the particle count");
  sub->add_flag("--json", opts->json, "Print one JSON object on stdout instead of a table");
  sub->add_option("--max-dt", opts->eval.max_dt, "Association tolerance [s]")->capture_default_str();
  return {sub, [opts] {
            std::vector<fs::path> inputs;
            for (const fs::path dir : opts->runs)
              inputs.insert(inputs.end(), {dir / "summary.json", dir / "trajectory_best.tum"});
            if (auto st = refuse_overwriting_inputs(opts->out, inputs); !st) return report(st);
            std::vector<localize::SweepRun> runs;
            for (const auto& dir : opts->runs) {
              auto run = read_run(dir);
              if (!run) return report(run.error());
              runs.push_back(std::move(*run));
            }
            std::vector<std::pair<std::string, std::vector<localize::DisagreementStats>>> results;
            for (const auto& sensor : opts->sensors) {
              auto stats = localize::sweep_disagreement(runs, sensor, opts->reference, opts->eval);
              if (!stats) return report(stats.error());
              results.emplace_back(sensor, std::move(*stats));
            }
            if (!opts->out.empty())
              if (auto st = localize::write_png(opts->out, fig3_chart(results, opts->reference)); !st) return report(st);
            if (opts->json) {
              nlohmann::json j = {{"reference", opts->reference}, {"sensors", nlohmann::json::object()}};
              for (const auto& [sensor, stats] : results) {
                auto& rows = j["sensors"][sensor] = nlohmann::json::array();
                for (const auto& s : stats)
                  rows.push_back({{"particles", s.particles}, {"pairs", s.pairs}, {"poses", s.poses},
                                  {"mean_xy_m", s.mean_xy}, {"stddev_xy_m", s.stddev_xy}, {"max_xy_m", s.max_xy}});
              }
              std::cout << j.dump() << "\n";
              return 0;
            }
            std::cout << fmt::format("{:<10} {:>9} {:>6} {:>10} {:>9} {:>9}\n", "sensor", "particles", "pairs",
                                     "mean [m]", "sd [m]", "max [m]");
            for (const auto& [sensor, stats] : results)
              for (const auto& s : stats)
                std::cout << fmt::format("{:<10} {:>9} {:>6} {:>10.3f} {:>9.3f} {:>9.3f}\n", sensor, s.particles,
                                         s.pairs, s.mean_xy, s.stddev_xy, s.max_xy);
            return 0;
          }};
}

}  // namespace texgrid::cli
