#include "formats/rosbag/tf_tree.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace texgrid::formats::rosbag {

void TfTree::add(const std::string& parent, const std::string& child, std::int64_t stamp_ns, const Pose3& T,
                 bool is_static) {
  Edge& e = edges_[child];
  if (e.parent != parent || e.is_static != is_static) e = Edge{parent, is_static, {}};
  if (is_static) {
    e.series = {{stamp_ns, T}};
    return;
  }
  const auto at = std::upper_bound(e.series.begin(), e.series.end(), stamp_ns,
                                   [](std::int64_t t, const Stamped& s) { return t < s.stamp_ns; });
  e.series.insert(at, {stamp_ns, T});
}

bool TfTree::has_frame(const std::string& frame) const {
  if (edges_.count(frame)) return true;
  return std::any_of(edges_.begin(), edges_.end(), [&](const auto& e) { return e.second.parent == frame; });
}

std::vector<std::string> TfTree::chain(const std::string& frame) const {
  std::vector<std::string> up = {frame};
  for (auto it = edges_.find(frame); it != edges_.end() && up.size() <= edges_.size(); it = edges_.find(it->second.parent)) {
    if (std::find(up.begin(), up.end(), it->second.parent) != up.end()) break;  // a cycle: stop at the repeat
    up.push_back(it->second.parent);
  }
  return up;
}

Result<Pose3> TfTree::edge_at(const std::string& child, const Edge& e, std::int64_t t) const {
  const auto& s = e.series;
  if (e.is_static || s.size() == 1) {
    if (!e.is_static && std::abs(double(t - s.front().stamp_ns)) * 1e-9 > config_.max_extrapolation_s)
      return BadInput(fmt::format("transform {} -> {}: only one at {:.3f} s, none near {:.3f} s", e.parent, child,
                                  s.front().stamp_ns * 1e-9, t * 1e-9));
    return s.front().T;
  }
  const double tolerance_ns = config_.max_extrapolation_s * 1e9;
  if (double(s.front().stamp_ns - t) > tolerance_ns || double(t - s.back().stamp_ns) > tolerance_ns)
    return BadInput(fmt::format("transform {} -> {}: {:.3f} s is outside its span {:.3f} .. {:.3f} s (by more than {} s)",
                                e.parent, child, t * 1e-9, s.front().stamp_ns * 1e-9, s.back().stamp_ns * 1e-9,
                                config_.max_extrapolation_s));
  if (t <= s.front().stamp_ns) return s.front().T;
  if (t >= s.back().stamp_ns) return s.back().T;
  const auto after = std::upper_bound(s.begin(), s.end(), t, [](std::int64_t x, const Stamped& v) { return x < v.stamp_ns; });
  const auto& a = *(after - 1);
  const auto& b = *after;
  const double f = b.stamp_ns > a.stamp_ns ? double(t - a.stamp_ns) / double(b.stamp_ns - a.stamp_ns) : 0.0;
  Pose3 T = Pose3::Identity();
  T.translation() = (1.0 - f) * a.T.translation() + f * b.T.translation();
  T.linear() = Eigen::Quaterniond(a.T.linear()).slerp(f, Eigen::Quaterniond(b.T.linear())).toRotationMatrix();
  return T;
}

Result<Pose3> TfTree::lookup(const std::string& target, const std::string& source, std::int64_t t) const {
  if (target == source) return Pose3::Identity();
  for (const auto* f : {&target, &source})
    if (!has_frame(*f)) return BadInput(fmt::format("frame '{}' is in no transform on /tf or /tf_static", *f));
  const auto up_source = chain(source), up_target = chain(target);
  // The lowest common ancestor: the first frame of the source's chain that the target's chain holds.
  std::size_t common_s = 0, common_t = 0;
  bool found = false;
  for (std::size_t i = 0; i < up_source.size() && !found; ++i) {
    const auto it = std::find(up_target.begin(), up_target.end(), up_source[i]);
    if (it != up_target.end()) common_s = i, common_t = static_cast<std::size_t>(it - up_target.begin()), found = true;
  }
  if (!found)
    return BadInput(fmt::format("frames '{}' and '{}' are in separate transform trees (roots '{}' and '{}')", target,
                                source, up_target.back(), up_source.back()));
  // T_common_frame along each chain.
  auto to_common = [&](const std::vector<std::string>& up, std::size_t n) -> Result<Pose3> {
    Pose3 T = Pose3::Identity();
    for (std::size_t i = 0; i < n; ++i) {
      auto step = edge_at(up[i], edges_.at(up[i]), t);
      if (!step) return step;
      T = *step * T;
    }
    return T;
  };
  auto T_common_source = to_common(up_source, common_s);
  if (!T_common_source) return T_common_source;
  auto T_common_target = to_common(up_target, common_t);
  if (!T_common_target) return T_common_target;
  return Pose3(T_common_target->inverse() * *T_common_source);
}

std::vector<TfTree::FrameInfo> TfTree::frames() const {
  std::set<std::string> names;
  for (const auto& [child, e] : edges_) names.insert(child), names.insert(e.parent);
  std::vector<FrameInfo> out;
  for (const auto& name : names) {
    FrameInfo info{name, "", false, 0};
    if (const auto it = edges_.find(name); it != edges_.end())
      info.parent = it->second.parent, info.is_static = it->second.is_static, info.transforms = it->second.series.size();
    out.push_back(info);
  }
  return out;
}

std::vector<std::int64_t> TfTree::dynamic_stamps(const std::string& target, const std::string& source) const {
  std::vector<std::int64_t> stamps;
  const auto up_target = chain(target);
  for (const auto& frame : chain(source)) {
    if (std::find(up_target.begin(), up_target.end(), frame) != up_target.end()) break;
    const auto e = edges_.find(frame);
    if (e == edges_.end() || e->second.is_static) continue;
    for (const auto& s : e->second.series) stamps.push_back(s.stamp_ns);
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  return stamps;
}

}  // namespace texgrid::formats::rosbag
