#include "pipeline/register/target_align.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace texgrid::pipeline {
namespace {

struct WorldTarget {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  Eigen::Vector3d mean() const { return sum / count; }
};

/// Local and world positions of the targets `scan` shares with the placed ones.
std::pair<Eigen::Matrix3Xd, Eigen::Matrix3Xd> shared(const ScanTargets& scan,
                                                     const std::map<std::string, WorldTarget>& world) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> hits;
  for (const auto& [name, local] : scan)
    if (const auto it = world.find(name); it != world.end()) hits.emplace_back(local, it->second.mean());
  Eigen::Matrix3Xd src(3, hits.size()), dst(3, hits.size());
  for (std::size_t k = 0; k < hits.size(); ++k) src.col(k) = hits[k].first, dst.col(k) = hits[k].second;
  return {src, dst};
}

/// Three or more targets that span more than a line (a plane suffices for a rigid fit).
bool well_spread(const Eigen::Matrix3Xd& pts) {
  if (pts.cols() < 3) return false;
  const Eigen::Matrix3Xd centred = pts.colwise() - pts.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
  const auto sv = svd.singularValues();
  return sv[0] > 1e-9 && sv[1] > 1e-3 * sv[0];
}

void place(const ScanTargets& scan, const formats::Pose3& T, std::map<std::string, WorldTarget>& world) {
  for (const auto& [name, local] : scan) {
    auto& w = world[name];
    w.sum += T * local;
    ++w.count;
  }
}

}  // namespace

TargetAlignment align_by_targets(const std::vector<ScanTargets>& targets, const std::vector<formats::Pose3>& initial,
                                 std::size_t anchor) {
  const std::size_t n = initial.size();
  TargetAlignment out{initial, std::vector<bool>(n, false), std::vector<int>(n, 0), std::vector<double>(n, 0.0)};
  if (anchor >= n || targets.size() != n) return out;
  std::map<std::string, WorldTarget> world;
  out.aligned[anchor] = true;
  place(targets[anchor], initial[anchor], world);
  while (true) {
    std::size_t best = n;
    long best_count = 2;
    for (std::size_t k = 0; k < n; ++k) {
      if (out.aligned[k]) continue;
      const auto [src, dst] = shared(targets[k], world);
      if (src.cols() > best_count && well_spread(src)) best = k, best_count = src.cols();
    }
    if (best == n) break;
    const auto [src, dst] = shared(targets[best], world);
    const Eigen::Matrix4d M = Eigen::umeyama(src, dst, false);  // dst ≈ T · src
    formats::Pose3 T = formats::Pose3::Identity();
    T.linear() = M.topLeftCorner<3, 3>();
    T.translation() = M.topRightCorner<3, 1>();
    const Eigen::Matrix3Xd residual = (T * src) - dst;
    out.T_world_scanner[best] = T;
    out.aligned[best] = true;
    out.shared_targets[best] = static_cast<int>(src.cols());
    out.rmse_m[best] = std::sqrt(residual.colwise().squaredNorm().mean());
    place(targets[best], T, world);
  }
  return out;
}

std::size_t consensus_target_anchor(const std::vector<ScanTargets>& targets, const std::vector<formats::Pose3>& initial,
                                    const std::vector<std::size_t>& posed, double shift_m, double turn_rad) {
  std::size_t best = posed.empty() ? 0 : posed.front();
  int best_agreeing = -1;
  for (const auto a : posed) {
    const auto aligned = align_by_targets(targets, initial, a);
    int agreeing = 0;
    for (const auto b : posed) {
      if (b == a || !aligned.aligned[b]) continue;
      const formats::Pose3 d = initial[b].inverse() * aligned.T_world_scanner[b];
      if (d.translation().norm() < shift_m && Eigen::AngleAxisd(d.linear()).angle() < turn_rad) ++agreeing;
    }
    if (agreeing > best_agreeing) best_agreeing = agreeing, best = a;
  }
  return best;
}

}  // namespace texgrid::pipeline
