#include "cli/register_options.hpp"

namespace texgrid::cli {

void add_register_options(CLI::App& sub, RegisterOptions& o) {
  sub.add_option("SCANS", o.scans, "Input scans.yaml with initial poses")->required();
  sub.add_option("-o,--output", o.out, "Registered scans.yaml to write")->required();
  sub.add_option("--method", o.method, "Pairwise method: gicp (default), ndt or icp");
  sub.add_option("--targets", o.targets, "targets.yaml: named target centres per scan (scanner frame)");
  sub.add_flag("--targets-only", o.targets_only, "Poses from the targets alone, no ICP refinement")->needs("--targets");
  sub.add_flag("--allow-partial", o.allow_partial, "Leave failed scans out instead of failing");
  sub.add_flag("--ignore-poses", o.ignore_poses,
               "Register as if no scan had a pose (features, no initial guess; the poses' verticals level the scans)");
  sub.add_flag("--upright", o.upright, "Scans are levelled (z up): search x, y, z and yaw only, without poses");
  sub.add_flag("--strict", o.strict,
               "Exit 3 when a scan is left out or suspect (the output is still written, with its left_out list and flags)");
  sub.add_flag("--level", o.level, "Rotate the map so that the floor is z = 0 (recorded under 'level:')");
  sub.add_option("--voxel", o.voxel_m, "Finest voxel edge [m]; levels 8x, 2x, 1x (default 0.05)")->check(CLI::PositiveNumber);
  sub.add_option("--graph-partners", o.graph_partners,
                 "Global refinement over each scan's N most overlapping partners (default 0: every overlapping pair)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--source-points", o.source_points,
                 "GICP/ICP align with at most about N evenly spread points of each source level (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  // the same registration in independent tasks (cli/register_pair_tasks.hpp)
  sub.add_flag("--grow", o.grow, "Task 1 of 3: grow the map scan by scan and write it with the pose graph's pairs to -o (JSON)");
  sub.add_option("--pairs", o.pairs, "Task 2 of 3: align share I/N of the pose graph's pairs of --grown, write them to -o (JSON)");
  sub.add_option("--solve", o.solve, "Task 3 of 3: solve the pose graph over these pair files (of --grown) and write -o")
      ->expected(1, -1);
  sub.add_option("--grown", o.grown, "The file --grow wrote (for --pairs and --solve)");
}

}  // namespace texgrid::cli
