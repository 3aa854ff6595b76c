// The seed paper's Fig. 3 in full, from a sweep stage's runs (SENSOR_pN_sK/, `texgrid localize`
// folders): per sensor and particle count, the best lineage (the paper's estimate) and the weighted
// mean, each against the reference sensor's runs (every seed against every seed, the paper's
// measure) and against the ground truth (reference.tum), as a chart and a table.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <opencv2/imgcodecs.hpp>

#include "cli/runner/report_parts.hpp"
#include "cli/runner/stage_executor.hpp"
#include "formats/trajectory.hpp"
#include "localize/eval/charts.hpp"
#include "localize/eval/disagreement.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

constexpr double kTrackedMaxM = 0.5;  ///< [m] a run tracks when its best lineage never strays further from the truth

struct Fig3Run {
  std::string sensor;
  int particles = 0;
  std::uint64_t seed = 0;
  formats::Trajectory best, mean;        ///< trajectory_best.tum, trajectory_mean.tum
  std::optional<formats::Trajectory> truth;  ///< reference.tum (only when the log had ground truth)
  double update_s = 0.0;                 ///< [s] wall time of the run's filter updates
};

/// Mean and max over pooled pose distances.
struct Pooled {
  std::size_t poses = 0;
  double sum = 0.0, max = 0.0;
  void add(const std::vector<localize::PoseDisagreement>& d) {
    for (const auto& p : d) ++poses, sum += p.xy, max = std::max(max, p.xy);
  }
  std::string cells() const {
    return poses == 0 ? "<td>&ndash;</td><td>&ndash;</td>"
                      : fmt::format("<td>{:.3f}</td><td>{:.3f}</td>", sum / double(poses), max);
  }
  double mean_or_nan() const { return poses == 0 ? std::nan("") : sum / double(poses); }
  double max_or_nan() const { return poses == 0 ? std::nan("") : max; }
};

/// A sensor name as the page may show it unescaped (the sensor kinds' spellings).
bool plain_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

Result<Fig3Run> read_fig3_run(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  std::ifstream in(summary);
  if (!in) return BadInput(summary.string() + ": cannot read");
  Fig3Run run;
  try {
    const auto j = nlohmann::json::parse(in);
    run.sensor = j.at("sensor").get<std::string>();
    run.seed = j.at("seed").get<std::uint64_t>();
    run.particles = j.at("particles_requested").get<int>();
    run.update_s = j.value("mean_update_ms", 0.0) * double(j.value("updates", 0)) / 1000.0;
  } catch (const nlohmann::json::exception& e) {
    return BadInput(fmt::format("{}: {}", summary.string(), e.what()));
  }
  if (!plain_name(run.sensor)) return BadInput(summary.string() + ": field sensor: not a sensor name");
  auto best = formats::read_tum(dir / "trajectory_best.tum");
  if (!best) return best.error();
  auto mean = formats::read_tum(dir / "trajectory_mean.tum");
  if (!mean) return mean.error();
  run.best = std::move(*best), run.mean = std::move(*mean);
  if (fs::exists(dir / "reference.tum")) {
    auto truth = formats::read_tum(dir / "reference.tum");
    if (!truth) return truth.error();
    run.truth = std::move(*truth);
  }
  return run;
}

/// One table row: a sensor at one particle count.
struct Fig3Row {
  int runs = 0, reference_runs = 0, tracked = 0, with_truth = 0;
  Pooled reference_best, reference_mean, truth_best, truth_mean;
  double update_s = 0.0;
};

Fig3Row fig3_row(const std::vector<const Fig3Run*>& runs, const std::vector<const Fig3Run*>& reference) {
  Fig3Row row;
  row.runs = int(runs.size()), row.reference_runs = int(reference.size());
  for (const auto* r : runs) {
    row.update_s += r->update_s / double(runs.size());
    for (const auto* q : reference) {
      row.reference_best.add(localize::xy_disagreement(r->best, q->best));
      row.reference_mean.add(localize::xy_disagreement(r->mean, q->mean));
    }
    if (!r->truth) continue;
    const auto best = localize::xy_disagreement(r->best, *r->truth);
    Pooled own;
    own.add(best);
    ++row.with_truth;
    row.tracked += own.max_or_nan() <= kTrackedMaxM ? 1 : 0;  // false for NaN: no pose to judge
    row.truth_best.add(best);
    row.truth_mean.add(localize::xy_disagreement(r->mean, *r->truth));
  }
  return row;
}

cv::Mat fig3_chart(const std::string& sensor, const std::string& reference, const std::map<int, Fig3Row>& rows) {
  struct Line {
    std::string label;
    cv::Scalar color;
    double (*value)(const Fig3Row&);
  };
  // The paper's pair first: red max, blue mean (best lineage against the reference).
  const Line lines[] = {
      {"vs " + reference + ", best lineage, max", {40, 40, 210}, [](const Fig3Row& r) { return r.reference_best.max_or_nan(); }},
      {"vs " + reference + ", best lineage, mean", {200, 90, 0}, [](const Fig3Row& r) { return r.reference_best.mean_or_nan(); }},
      {"vs " + reference + ", weighted mean, mean", {200, 170, 90}, [](const Fig3Row& r) { return r.reference_mean.mean_or_nan(); }},
      {"vs truth, best lineage, max", {60, 60, 60}, [](const Fig3Row& r) { return r.truth_best.max_or_nan(); }},
      {"vs truth, best lineage, mean", {0, 150, 0}, [](const Fig3Row& r) { return r.truth_best.mean_or_nan(); }},
      {"vs truth, weighted mean, mean", {0, 140, 255}, [](const Fig3Row& r) { return r.truth_mean.mean_or_nan(); }},
  };
  std::vector<localize::ChartSeries> series;
  for (const auto& line : lines) {
    localize::ChartSeries s{line.label, {}, {}, {}, line.color, true};
    for (const auto& [n, row] : rows)
      if (const double v = line.value(row); !std::isnan(v)) s.x.push_back(n), s.y.push_back(v);
    series.push_back(std::move(s));
  }
  return localize::plot_chart(series, {fmt::format("{}: X-Y error against {} and the truth (seed paper, Fig. 3)", sensor, reference),
                                       "particles", "[m]"});
}

/// The tables and charts of one robot log's runs (a building's storey: `storey` names its subfolder).
std::string fig3_group(const fs::path& folder, const std::string& storey, const std::string& reference,
                       ReportParts& parts) {
  std::vector<Fig3Run> runs;
  std::string skipped;
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_directory() && fs::exists(e.path() / "summary.json")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const auto& dir : dirs) {
    auto run = read_fig3_run(dir);
    if (run) runs.push_back(std::move(*run));
    else skipped += "<li>" + escape_html(run.error().message) + "</li>";
  }
  std::map<std::string, std::map<int, std::vector<const Fig3Run*>>> by_sensor;  // sensor -> count -> runs
  for (const auto& r : runs) by_sensor[r.sensor][r.particles].push_back(&r);
  std::string html;
  const auto ref = by_sensor.find(reference);
  for (const auto& [sensor, counts] : by_sensor) {
    if (sensor == reference) continue;
    std::map<int, Fig3Row> rows;
    int seeds = 0;
    for (const auto& [n, rs] : counts) {
      static const std::vector<const Fig3Run*> kNone;
      const auto& refs = ref == by_sensor.end() || !ref->second.contains(n) ? kNone : ref->second.at(n);
      rows.emplace(n, fig3_row(rs, refs));
      seeds = std::max(seeds, int(rs.size()));
    }
    html += fmt::format("<h4>{}{}: best lineage and weighted mean, against {} and the truth ({} seeds per count)</h4>\n",
                        storey.empty() ? "" : storey + ", ", sensor, reference, seeds);
    std::vector<uchar> png;
    if (cv::imencode(".png", fig3_chart(sensor, reference, rows), png)) {
      const std::string name = parts.files_prefix + "fig3_" + (storey.empty() ? "" : storey + "_") + sensor + ".png";
      parts.files.emplace_back(name, std::string(png.begin(), png.end()));
      html += fmt::format("<figure><img loading=lazy alt=\"{0} Fig. 3\" src=\"{1}\"><figcaption>{0}: X-Y error per particle "
                          "count; against {2}: every seed against every {2} seed</figcaption></figure>\n",
                          sensor, name, reference);
    }
    html += fmt::format("<table><tr><th>particles</th><th>runs</th><th>{0} runs</th><th>vs {0}, best: mean [m]</th><th>max [m]</th>"
                        "<th>vs {0}, weighted mean: mean [m]</th><th>max [m]</th><th>vs truth, best: mean [m]</th><th>max [m]</th>"
                        "<th>vs truth, weighted mean: mean [m]</th><th>max [m]</th><th>tracked (best within {1} m)</th>"
                        "<th>update s per run</th></tr>\n",
                        reference, kTrackedMaxM);
    for (const auto& [n, r] : rows)
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td>{}{}{}{}<td>{}</td><td>{:.1f}</td></tr>\n", n, r.runs,
                          r.reference_runs, r.reference_best.cells(), r.reference_mean.cells(), r.truth_best.cells(),
                          r.truth_mean.cells(), r.with_truth > 0 ? fmt::format("{}/{}", r.tracked, r.with_truth) : "&ndash;",
                          r.update_s);
    html += "</table>\n";
  }
  if (!skipped.empty()) html += "<p>Run folders left out of Fig. 3:</p><ul>" + skipped + "</ul>\n";
  return html;
}

}  // namespace

std::string fig3_section(const StageOutcome& stage, ReportParts& parts) {
  const std::string reference = stage.summary.value("reference", std::string("laser"));
  std::string html = fig3_group(stage.folder, "", reference, parts);
  std::vector<fs::path> storeys;  // a building's sweep: one subfolder of runs per storey
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(stage.folder, ec))
    if (const std::string name = e.path().filename().string();
        e.is_directory() && name.starts_with("storey_") && plain_name(name) && !fs::exists(e.path() / "summary.json"))
      storeys.push_back(e.path());
  std::sort(storeys.begin(), storeys.end());
  for (const auto& dir : storeys) html += fig3_group(dir, dir.filename().string(), reference, parts);
  double cpu = 0.0;
  bool measured = false;
  for (const auto& t : stage.tasks)
    if (t.usage) cpu += t.usage->cpu_seconds, measured = true;
  if (measured && !html.empty()) html += fmt::format("<p>The sweep's runs took {:.0f} CPU s in all.</p>\n", cpu);
  return html;
}

}  // namespace texgrid::pipeline
