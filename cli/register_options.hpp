#pragma once
// The options of `texgrid register` and their parsing. The runner's register stage is read into
// the same struct (its files left empty) and typed back into these options.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/register/registration.hpp"

namespace texgrid::cli {

struct RegisterOptions {
  std::string scans, out, targets;  ///< SCANS, -o, --targets
  std::string method = std::string(pipeline::registration_method_name(pipeline::PairConfig{}.method));
  bool targets_only = false, allow_partial = false;
  bool ignore_poses = false, upright = false, strict = false, level = false;
  double voxel_m = pipeline::PreprocessConfig{}.voxel_m;  ///< finest level; the levels are 8x, 2x, 1x
  int graph_partners = pipeline::RegistrationConfig{}.graph_partners;
  std::size_t source_points = pipeline::PairConfig{}.max_source_points;
  /// The registration as tasks (register_pair_tasks.hpp): --grow, --pairs I/N, --solve PAIRS..., --grown
  bool grow = false;
  std::string pairs, grown;
  std::vector<std::string> solve;

  bool operator==(const RegisterOptions&) const = default;
};

/// Adds the options and positionals to the subcommand, bound to `o`.
void add_register_options(CLI::App& sub, RegisterOptions& o);

}  // namespace texgrid::cli
