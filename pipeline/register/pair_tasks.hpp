#pragma once
// register_scans in independent tasks (registration.hpp's steps): one task grows the map (steps
// 1-3) and lists the pose graph's pairs, any number of tasks align a share of those pairs each
// (step 4's alignments, preparing only the scans of their pairs), and one solves the pose graph
// over all of them and measures the final figures (step 4's graph, step 5). Every task runs the
// same code on the same inputs as the single process, so the poses are the same, bit for bit.
#include <cstddef>
#include <utility>
#include <vector>

#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline {

/// What the pair tasks and the solve start from: the report after the map grew (poses, order,
/// each scan's alignment to the map) and the graph's pairs (i target, j source; i < j).
struct GrownRegistration {
  RegistrationReport report;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
};

/// Steps 1-3 and the pairs. Errors as register_scans'; kUsage when config.refine is off (no pairs).
Result<GrownRegistration> grow_registration(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                            const formats::ProgressFn& progress = {});

/// Pairs [first, last) of `grown.pairs` of share `task` (0-based) of `tasks` contiguous shares.
std::pair<std::size_t, std::size_t> pair_share(std::size_t pairs, std::size_t task, std::size_t tasks);

/// The alignments of pairs [first, last) of `grown.pairs`, in that order.
Result<std::vector<PairOutcome>> align_pairs(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                             const GrownRegistration& grown, std::size_t first, std::size_t last);

/// The pose graph over `pairs` (every one of grown.pairs, in its order) and the final figures:
/// the report register_scans returns.
Result<RegistrationReport> solve_registration(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                              const GrownRegistration& grown, std::vector<PairOutcome> pairs);

}  // namespace texgrid::pipeline
