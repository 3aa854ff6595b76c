#pragma once
// Which pairwise results to believe when no scan's pose is known, and where that puts the scans:
// pairs that disagree around a triangle of the pose graph are dropped (a wrong match is off by
// metres; three right ones compose to identity), then a maximum spanning tree over the rest places
// each connected group of scans from its root. Pure functions over poses: no clouds.
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "formats/pose.hpp"

namespace texgrid::pipeline::global {

struct PairEdge {
  std::size_t target = 0, source = 0;
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  double weight = 0.0;  ///< how much to trust it (fitness): the spanning tree prefers heavy edges
  bool kept = true;
  std::string why;      ///< why it was dropped (empty while kept)
};

/// Every triangle of kept edges is composed. A triangle that does not close within shift_m /
/// turn_rad drops its edges that close no other triangle (kept = false, `why` names the scans), or,
/// when none of its three closes one, its lightest. Edges in no open triangle stay as they are.
void reject_inconsistent_cycles(std::vector<PairEdge>& edges, std::size_t scans, double shift_m, double turn_rad);

/// Two known poses a, b agree when the relative pose the pairs give them and the stated one differ
/// by less than shift_m / turn_rad, or, when larger, `sigmas` times their stated uncertainties
/// combined (sqrt(sigma_a² + sigma_b²)): a rough pose is not overruled within its own sigma.
struct KnownPoseAgreement {
  double shift_m = 0.25;
  double turn_rad = 3.0 * M_PI / 180.0;
  double sigmas = 3.0;
  std::vector<double> sigma_m, sigma_rad;  ///< per scan, or empty: the fixed bounds alone
};

struct Placement {
  std::vector<std::optional<formats::Pose3>> T_world_scanner;  ///< nullopt: not placed
  /// Per scan: a known pose that disagrees with its group's frame (the known pose agreeing with
  /// the most others): placed by its pairs instead; how far its stated pose is from there in `why_overruled`.
  std::vector<bool> overruled;
  std::vector<std::string> why_overruled;
  std::vector<std::size_t> order;  ///< placed scans, each group's root first, then breadth first
  std::vector<std::string> why_not;  ///< per scan: why it was not placed (empty when placed)
  std::vector<std::size_t> tree_edges;  ///< indices into the edges: the spanning tree
};

/// A maximum spanning forest over the kept edges. A group holding scans of known pose is placed
/// from the one whose stated pose agrees (through the tree's pairs) with the most other known
/// poses of the group, the first of them on a tie; its known-pose scans keep their poses, except
/// those that disagree with that frame while at least two known poses agree on it (overruled:
/// placed by their pairs). With one wrong known pose among right ones, the frame is the right
/// ones', whichever comes first. When no scan's pose is known, the largest group is placed with
/// its first scan at the identity. Scans of other groups are not placed: nothing ties them to
/// the placed frame.
Placement place_scans(const std::vector<PairEdge>& edges, const std::vector<std::optional<formats::Pose3>>& known,
                      const KnownPoseAgreement& agreement = {});

}  // namespace texgrid::pipeline::global
