// Cycle checks and placement over the pair graph (pair_graph.hpp).
#include "pipeline/register/global/pair_graph.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>

namespace texgrid::pipeline::global {
namespace {

using formats::Pose3;

/// T_a_b from an edge between a and b.
Pose3 relative(const PairEdge& e, std::size_t a) { return e.target == a ? e.T_target_source : e.T_target_source.inverse(); }

std::size_t other(const PairEdge& e, std::size_t a) { return e.target == a ? e.source : e.target; }

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

void reject_inconsistent_cycles(std::vector<PairEdge>& edges, std::size_t scans, double shift_m, double turn_rad) {
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> index;  // (low, high) -> kept edge
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (edges[k].kept) index[{std::min(edges[k].target, edges[k].source), std::max(edges[k].target, edges[k].source)}] = k;
  const auto edge_of = [&](std::size_t a, std::size_t b) -> const std::size_t* {
    const auto it = index.find({std::min(a, b), std::max(a, b)});
    return it == index.end() ? nullptr : &it->second;
  };
  std::vector<int> consistent(edges.size(), 0);
  struct Open {
    std::array<std::size_t, 3> edges;
    std::string what;
  };
  std::vector<Open> open;  // triangles that do not close
  for (std::size_t i = 0; i < scans; ++i)
    for (std::size_t j = i + 1; j < scans; ++j) {
      const auto* ij = edge_of(i, j);
      if (!ij) continue;
      for (std::size_t k = j + 1; k < scans; ++k) {
        const auto* jk = edge_of(j, k);
        const auto* ki = edge_of(k, i);
        if (!jk || !ki) continue;
        const Pose3 loop = relative(edges[*ij], i) * relative(edges[*jk], j) * relative(edges[*ki], k);
        const double shift = loop.translation().norm(), turn = Eigen::AngleAxisd(loop.linear()).angle();
        if (shift < shift_m && turn < turn_rad) {
          for (const auto e : {*ij, *jk, *ki}) ++consistent[e];
          continue;
        }
        open.push_back({{*ij, *jk, *ki}, fmt::format("{}-{}-{} ({:.2f} m / {:.1f} deg)", i, j, k, shift, turn * 180.0 / M_PI)});
      }
    }
  // An open triangle blames its edge that closes no triangle; when several close none, the
  // lightest of them (one wrong edge opens the triangle; the other may be a right bridge that
  // has no other triangle).
  for (const auto& t : open) {
    std::vector<std::size_t> blamed;
    for (const auto e : t.edges)
      if (consistent[e] == 0) blamed.push_back(e);
    if (blamed.size() > 1)
      blamed = {*std::min_element(blamed.begin(), blamed.end(),
                                  [&](std::size_t a, std::size_t b) { return edges[a].weight < edges[b].weight; })};
    for (const auto e : blamed)
      if (edges[e].kept) {
        edges[e].kept = false;
        edges[e].why = "inconsistent around the cycle of scans " + t.what;
      }
  }
}

namespace {

/// T_start_x for every scan x of start's group, through the spanning tree (nullopt elsewhere).
std::vector<std::optional<Pose3>> tree_poses_from(std::size_t start, const std::vector<PairEdge>& edges,
                                                  const std::vector<std::vector<std::size_t>>& tree) {
  std::vector<std::optional<Pose3>> T(tree.size());
  T[start] = Pose3::Identity();
  std::queue<std::size_t> todo;
  todo.push(start);
  while (!todo.empty()) {
    const auto s = todo.front();
    todo.pop();
    for (const auto k : tree[s]) {
      const auto c = other(edges[k], s);
      if (T[c]) continue;
      T[c] = Pose3(*T[s] * relative(edges[k], s));
      todo.push(c);
    }
  }
  return T;
}

/// How far apart two poses of one scan are, as (m, rad).
std::pair<double, double> apart(const Pose3& a, const Pose3& b) {
  const Pose3 d = a.inverse() * b;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle()};
}

}  // namespace

Placement place_scans(const std::vector<PairEdge>& edges, const std::vector<std::optional<Pose3>>& known,
                      const KnownPoseAgreement& agreement) {
  const std::size_t n = known.size();
  Placement out;
  out.T_world_scanner.assign(n, std::nullopt);
  out.why_not.assign(n, {});
  out.overruled.assign(n, false);
  out.why_overruled.assign(n, {});
  // Kruskal: heaviest kept edges first.
  std::vector<std::size_t> by_weight;
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (edges[k].kept) by_weight.push_back(k);
  std::stable_sort(by_weight.begin(), by_weight.end(),
                   [&](std::size_t a, std::size_t b) { return edges[a].weight > edges[b].weight; });
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::vector<std::size_t>> tree(n);  // edge indices per scan
  for (const auto k : by_weight) {
    const auto a = find_root(parent, edges[k].target), b = find_root(parent, edges[k].source);
    if (a == b) continue;
    parent[a] = b;
    tree[edges[k].target].push_back(k);
    tree[edges[k].source].push_back(k);
    out.tree_edges.push_back(k);
  }
  std::map<std::size_t, std::vector<std::size_t>> groups;  // root -> members, ascending
  for (std::size_t s = 0; s < n; ++s) groups[find_root(parent, s)].push_back(s);
  const bool any_known = std::any_of(known.begin(), known.end(), [](const auto& p) { return p.has_value(); });
  std::size_t largest = n;
  if (!any_known)
    for (const auto& [root, members] : groups)
      if (largest == n || members.size() > groups[largest].size()) largest = root;
  const auto bound = [&](const std::vector<double>& sigma, std::size_t a, std::size_t b, double floor) {
    if (sigma.size() != n) return floor;
    return std::max(floor, agreement.sigmas * std::hypot(sigma[a], sigma[b]));
  };
  // Known poses a, b: b where a's stated pose and the pairs put it (world_b) against b's stated one.
  const auto agree = [&](std::size_t a, std::size_t b, const Pose3& world_b) {
    const auto [m, rad] = apart(world_b, *known[b]);
    return m < bound(agreement.sigma_m, a, b, agreement.shift_m) && rad < bound(agreement.sigma_rad, a, b, agreement.turn_rad);
  };
  std::vector<std::pair<std::size_t, std::size_t>> roots;  // (anchor, group root) of the placed groups
  for (const auto& [root, members] : groups) {
    // The known scan whose stated pose, carried through the tree, agrees with the most other known poses.
    std::size_t anchor = n;
    int best = -1;
    for (const auto a : members) {
      if (!known[a]) continue;
      const auto T_a = tree_poses_from(a, edges, tree);
      int agreeing = 0;
      for (const auto b : members)
        if (b != a && known[b] && agree(a, b, *known[a] * *T_a[b])) ++agreeing;
      if (agreeing > best) best = agreeing, anchor = a;
    }
    if (anchor != n) {
      roots.push_back({anchor, root});
      if (best < 1) continue;  // no two known poses agree: nothing to overrule on
      const auto T_anchor = tree_poses_from(anchor, edges, tree);
      for (const auto b : members) {
        if (b == anchor || !known[b]) continue;
        const Pose3 by_pairs = *known[anchor] * *T_anchor[b];
        if (agree(anchor, b, by_pairs)) continue;
        out.overruled[b] = true;
        const auto [m, rad] = apart(by_pairs, *known[b]);
        out.why_overruled[b] = fmt::format("its stated pose is {:.2f} m / {:.1f} deg from where its pairs put it in the frame "
                                           "that {} of the known poses agree on",
                                           m, rad * 180.0 / M_PI, best + 1);
      }
    } else if (root == largest) {
      roots.push_back({members.front(), root});
    }
  }
  std::sort(roots.begin(), roots.end());
  for (const auto& [start, root] : roots) {
    out.T_world_scanner[start] = known[start] ? *known[start] : Pose3::Identity();
    std::queue<std::size_t> todo;
    todo.push(start);
    while (!todo.empty()) {
      const auto s = todo.front();
      todo.pop();
      out.order.push_back(s);
      for (const auto k : tree[s]) {
        const auto c = other(edges[k], s);
        if (out.T_world_scanner[c]) continue;
        out.T_world_scanner[c] =
            known[c] && !out.overruled[c] ? *known[c] : Pose3(*out.T_world_scanner[s] * relative(edges[k], s));
        todo.push(c);
      }
    }
  }
  for (std::size_t s = 0; s < n; ++s)
    if (!out.T_world_scanner[s])
      out.why_not[s] = groups[find_root(parent, s)].size() == 1
                           ? "matches no other scan reliably"
                           : fmt::format("its group of {} scans is tied to none of the placed scans",
                                         groups[find_root(parent, s)].size());
  return out;
}

}  // namespace texgrid::pipeline::global
