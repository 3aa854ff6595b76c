#include "pipeline/register/pair_tasks.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "pipeline/register/multi_scan_stage.hpp"
#include "pipeline/register/trust_region.hpp"

namespace texgrid::pipeline {

Result<GrownRegistration> grow_registration(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                            const formats::ProgressFn& progress) {
  if (scans.empty()) return StageFailed("no scans to register");
  if (!config.refine) return Error{ErrorCode::kUsage, "registration pairs as tasks need the alignment (not --targets-only)"};
  multi_scan::Stage s{scans, config, {}, {}, {}};
  std::vector<formats::Pose3> initial;
  if (auto st = multi_scan::prepare_stage(s, initial); !st) return st.error();
  if (progress) progress(0.2);
  if (auto st = multi_scan::grow_map(s, initial, progress); !st) return st.error();
  GrownRegistration grown{s.report, multi_scan::graph_pairs(s)};
  if (progress) progress(1.0);
  return grown;
}

std::pair<std::size_t, std::size_t> pair_share(std::size_t pairs, std::size_t task, std::size_t tasks) {
  return {pairs * task / tasks, pairs * (task + 1) / tasks};
}

namespace {

/// A stage holding the grown report, with the scans `needed` marks prepared (all when empty).
Status stage_from(multi_scan::Stage& s, const GrownRegistration& grown, const std::vector<bool>& needed) {
  std::vector<formats::Pose3> initial;
  if (auto st = multi_scan::prepare_stage(s, initial, needed); !st) return st;
  if (grown.report.scans.size() != s.inputs.size())
    return BadInput(fmt::format("the grown registration has {} scans, the scan set {}", grown.report.scans.size(),
                                s.inputs.size()));
  for (std::size_t k = 0; k < s.inputs.size(); ++k)
    if (grown.report.scans[k].id != s.inputs[k].id)
      return BadInput(fmt::format("the grown registration's scan {} is '{}', the scan set's '{}'", k,
                                  grown.report.scans[k].id, s.inputs[k].id));
  const double seconds = s.report.preprocess_seconds, cpu_seconds = s.report.preprocess_cpu_seconds;
  s.report = grown.report;
  s.report.preprocess_seconds = seconds, s.report.preprocess_cpu_seconds = cpu_seconds;
  return {};
}

}  // namespace

Result<std::vector<PairOutcome>> align_pairs(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                             const GrownRegistration& grown, std::size_t first, std::size_t last) {
  if (first > last || last > grown.pairs.size())
    return Error{ErrorCode::kUsage, fmt::format("pairs {}..{} of {}", first, last, grown.pairs.size())};
  std::vector<bool> needed(scans.size(), false);
  for (std::size_t p = first; p < last; ++p) {
    const auto [i, j] = grown.pairs[p];
    if (i >= scans.size() || j >= scans.size())
      return BadInput(fmt::format("pair {} names scan {} of {}", p, std::max(i, j), scans.size()));
    needed[i] = needed[j] = true;
  }
  multi_scan::Stage s{scans, config, {}, {}, {}};
  if (auto st = stage_from(s, grown, needed); !st) return st.error();
  std::vector<PairOutcome> pairs(last - first);
  tbb::parallel_for(first, last, [&](std::size_t p) {
    pairs[p - first] = multi_scan::align_graph_pair(s, grown.pairs[p].first, grown.pairs[p].second);
  });
  return pairs;
}

Result<RegistrationReport> solve_registration(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                              const GrownRegistration& grown, std::vector<PairOutcome> pairs) {
  if (pairs.size() != grown.pairs.size())
    return BadInput(fmt::format("{} pair alignments for the {} pairs of the pose graph", pairs.size(), grown.pairs.size()));
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (pairs[p].target != grown.pairs[p].first || pairs[p].source != grown.pairs[p].second)
      return BadInput(fmt::format("pair alignment {} is of scans {} -> {}, the pose graph's pair {} of {} -> {}", p,
                                  pairs[p].source, pairs[p].target, p, grown.pairs[p].second, grown.pairs[p].first));
  multi_scan::Stage s{scans, config, {}, {}, {}};
  if (auto st = stage_from(s, grown, {}); !st) return st.error();
  multi_scan::solve_pose_graph(s, std::move(pairs));
  multi_scan::final_figures(s);
  multi_scan::judge_scans(s);
  return s.report;
}

}  // namespace texgrid::pipeline
