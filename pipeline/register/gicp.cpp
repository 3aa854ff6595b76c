// Gauss-Newton GICP / point-to-plane ICP on Eigen (see gicp.hpp).
#include "pipeline/register/gicp.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "formats/cloud_ops.hpp"
#include "formats/voxel_key.hpp"

namespace texgrid::pipeline::detail {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Blocks of this many points are reduced on their own and then summed in order: the same sums
/// whatever the thread count or schedule.
constexpr std::size_t kBlock = 1024;

/// Plane regularisation of small_gicp / Segal et al.: eigenvalues (1, 1, eps) along the PCA axes.
constexpr double kPlaneEps = 1e-3;

/// Damping of the Gauss-Newton system, relative to its largest diagonal entry.
constexpr double kDamping = 1e-2;

/// Converged when the mean cost per correspondence changes by less than this fraction.
constexpr double kFlatCost = 1e-3;

/// Covariance neighbours are looked for within this many voxel edges.
constexpr double kCovarianceRadiusVoxels = 2.5;

struct Normal {
  Matrix6d H = Matrix6d::Zero();
  /// J^T W J without the robust weights (only when they apply): what the geometry constrains,
  /// whatever the kernel makes of the residuals, decides the degenerate directions.
  Matrix6d H_geometry = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  double cost = 0.0;
  std::size_t count = 0;
  void add(const Normal& o) {
    H += o.H;
    H_geometry += o.H_geometry;
    b += o.b;
    cost += o.cost;
    count += o.count;
  }
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

/// exp of [rho, phi] on SE(3) (left Jacobian for the translation part).
formats::Pose3 se3_exp(const Vector6d& d) {
  const Eigen::Vector3d rho = d.head<3>(), phi = d.tail<3>();
  const double theta = phi.norm();
  formats::Pose3 T = formats::Pose3::Identity();
  const Eigen::Matrix3d W = skew(phi);
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity() + 0.5 * W;
  if (theta > 1e-10) {
    T.linear() = Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
    V = Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / (theta * theta) * W +
        (theta - std::sin(theta)) / (theta * theta * theta) * W * W;
  }
  T.translation() = V * rho;
  return T;
}

/// The linear system of one block of source points at pose T.
Normal block_system(const LevelCloud& target, const LevelCloud& source, const formats::Pose3& T,
                    const GaussNewtonParams& params, std::size_t begin, std::size_t end) {
  Normal n;
  const Eigen::Matrix3d R = T.linear();
  const std::size_t stride = std::max<std::size_t>(params.source_stride, 1);
  const bool geometry = params.robust_scale_m > 0.0 && params.degeneracy.min_eigenvalue_ratio > 0.0;
  for (std::size_t i = begin; i < end; i += stride) {
    const Eigen::Vector3d p = source.points[i].cast<double>();
    const Eigen::Vector3d Tp = T * p;
    Eigen::Vector3f facing;  // the source normal in the target frame, only when matches must face alike
    if (params.match_facing) facing = (R * source.normals[i].cast<double>()).cast<float>();
    const auto hit = target.grid->nearest_within(Tp.cast<float>(), params.max_correspondence_m,
                                                 params.match_facing ? &facing : nullptr);
    if (!hit) continue;
    const std::size_t j = hit->index;
    const Eigen::Vector3d e = target.points[j].cast<double>() - Tp;
    double w = 1.0;  // Geman-McClure weight of this correspondence
    if (params.robust_scale_m > 0.0) {
      const double k2 = params.robust_scale_m * params.robust_scale_m;
      // The distance along the target's normal, for GICP too: on a surface sampled at the voxel,
      // a correct match lies up to a voxel aside in the plane, and the full distance would
      // down-weight it as if it were an outlier (a target point without a normal: the full one).
      const Eigen::Vector3d nq = target.normals[j].cast<double>();
      const double d2 = nq.squaredNorm() > 0.0 ? std::pow(nq.dot(e), 2) : e.squaredNorm();
      w = (k2 / (k2 + d2)) * (k2 / (k2 + d2));
    }
    // d(T exp(d) p)/dd = R [I, -[p]x]; the residual q - T p has the opposite sign.
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = -R;
    J.rightCols<3>() = R * skew(p);
    if (params.model == ErrorModel::kPlaneToPlane) {
      const Eigen::Matrix3d C = target.covariances[j].cast<double>() + R * source.covariances[i].cast<double>() * R.transpose();
      const Eigen::Matrix3d W = w * C.inverse();
      n.H.noalias() += J.transpose() * W * J;
      if (geometry) n.H_geometry.noalias() += J.transpose() * C.inverse() * J;
      n.b.noalias() += J.transpose() * W * e;
      n.cost += e.dot(W * e);
    } else {
      const Eigen::Vector3d nq = target.normals[j].cast<double>();
      const Eigen::Matrix<double, 1, 6> Jn = nq.transpose() * J;
      const double r = nq.dot(e);
      n.H.noalias() += w * Jn.transpose() * Jn;
      if (geometry) n.H_geometry.noalias() += Jn.transpose() * Jn;
      n.b.noalias() += w * Jn.transpose() * r;
      n.cost += w * r * r;
    }
    ++n.count;
  }
  return n;
}

Normal linear_system(const LevelCloud& target, const LevelCloud& source, const formats::Pose3& T,
                     const GaussNewtonParams& params) {
  const std::size_t span = kBlock * std::max<std::size_t>(params.source_stride, 1);  // source indices per block
  const std::size_t blocks = (source.size() + span - 1) / span;
  std::vector<Normal> parts(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t k) {
    parts[k] = block_system(target, source, T, params, k * span, std::min(source.size(), (k + 1) * span));
  });
  Normal total;
  for (const auto& p : parts) total.add(p);  // in block order: deterministic
  return total;
}

}  // namespace

LevelCloud make_level(const formats::ColorCloud& cloud, double voxel_m, double search_m, int neighbors) {
  LevelCloud level;
  level.voxel_m = voxel_m;
  level.points = voxel_m > 0.0 ? formats::voxel_downsample(cloud, voxel_m).points : cloud.points;
  level.covariances.assign(level.size(), Eigen::Matrix3f::Identity());
  level.normals.assign(level.size(), Eigen::Vector3f::Zero());  // isolated points: no normal, match any side
  if (neighbors >= 3) {
    // The k nearest of a cloud thinned to voxel_m lie within about 2 voxels: a finer grid finds
    // them faster than the correspondence grid.
    const double covariance_m = voxel_m > 0.0 ? std::min(search_m, kCovarianceRadiusVoxels * voxel_m) : search_m;
    const NeighborGrid local(level.points, covariance_m);
    tbb::parallel_for(std::size_t{0}, level.size(), [&](std::size_t i) {
      thread_local std::vector<NeighborGrid::Hit> near;
      local.k_nearest_within(level.points[i], static_cast<std::size_t>(neighbors), covariance_m, near);
      if (near.size() < 3) return;  // isolated point: isotropic covariance, no normal
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& h : near) mean += level.points[h.index].cast<double>();
      mean /= static_cast<double>(near.size());
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& h : near) {
        const Eigen::Vector3d d = level.points[h.index].cast<double>() - mean;
        C.noalias() += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(C);  // closed form for 3x3, eigenvalues ascending
      const Eigen::Matrix3d U = eig.eigenvectors();
      const Eigen::Vector3d values(kPlaneEps, 1.0, 1.0);
      level.covariances[i] = (U * values.asDiagonal() * U.transpose()).cast<float>();
      Eigen::Vector3d normal = U.col(0);
      if (normal.dot(-level.points[i].cast<double>()) < 0.0) normal = -normal;  // towards the origin (sensor)
      level.normals[i] = normal.cast<float>();
    });
  }
  level.grid = std::make_shared<NeighborGrid>(level.points, search_m, level.normals);
  return level;
}

namespace {

/// Which way a normal faces, coarsely (the dominant axis and its sign; 6 for no normal): the merge
/// keeps both faces of a thin wall that fall into one voxel.
std::uint64_t facing_bucket(const Eigen::Vector3f& n) {
  if (n.squaredNorm() == 0.0F) return 6;
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return static_cast<std::uint64_t>(2 * axis + (n[axis] < 0.0F ? 1 : 0));
}

/// No voxel_key: its top bit is always clear.
constexpr std::uint64_t kNoKey = ~std::uint64_t{0};

/// The voxel and facing of p packed in 63 bits, or kNoKey beyond +-5e5 voxels per axis (26 km at
/// 5 cm), where the 20 bits per axis would wrap and merge far-apart points.
std::uint64_t voxel_key(const Eigen::Vector3f& p, double voxel_m, std::uint64_t bucket) {
  constexpr double kHalf = 1 << 19;
  std::int64_t k[3];
  for (int a = 0; a < 3; ++a) {
    const double v = std::floor(p[a] / voxel_m);
    if (!(v >= -kHalf && v < kHalf)) return kNoKey;  // NaN included
    k[a] = static_cast<std::int64_t>(v);
  }
  return formats::pack_voxel_key(k[0], k[1], k[2], 20) << 3 | bucket;
}

}  // namespace

bool LevelMerger::keep(std::uint64_t key) {
  const auto insert = [this](std::uint64_t k) {
    const int shift = 64 - std::countr_zero(slots_.size());  // Fibonacci hashing: the product's top bits
    for (std::size_t i = (k * 0x9E3779B97F4A7C15ULL) >> shift;; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i] == k) return false;
      if (slots_[i] == kNoKey) {
        slots_[i] = k;
        ++kept_;
        return true;
      }
    }
  };
  if (2 * (kept_ + 1) > slots_.size()) {  // grow fourfold and put the kept keys back
    std::vector<std::uint64_t> old(std::max<std::size_t>(64, 4 * slots_.size()), kNoKey);
    old.swap(slots_);
    kept_ = 0;
    for (const auto k : old)
      if (k != kNoKey) insert(k);
  }
  return insert(key);
}

void LevelMerger::add(const LevelCloud& part, const formats::Pose3& T) {
  if (empty_) merged_.voxel_m = part.voxel_m;
  empty_ = false;
  const std::size_t total = merged_.size() + part.size();
  merged_.points.reserve(total);
  merged_.covariances.reserve(total);
  merged_.normals.reserve(total);
  const Eigen::Isometry3f Tf = T.cast<float>();
  const Eigen::Matrix3f R = Tf.linear();
  for (std::size_t i = 0; i < part.size(); ++i) {
    const Eigen::Vector3f p = Tf * part.points[i];
    const Eigen::Vector3f n = R * part.normals[i];
    const std::uint64_t key = merged_.voxel_m > 0.0 ? voxel_key(p, merged_.voxel_m, facing_bucket(n)) : kNoKey;
    if (key != kNoKey && !keep(key)) continue;  // this voxel and facing already has a point: the earlier part's is kept
    merged_.points.push_back(p);
    merged_.normals.push_back(n);
    merged_.covariances.push_back(R * part.covariances[i] * R.transpose());
  }
}

LevelCloud LevelMerger::cloud(double search_m) const {
  LevelCloud out = merged_;
  out.grid = std::make_shared<NeighborGrid>(out.points, search_m, out.normals);
  return out;
}

namespace {

/// [m] RMS distance of the (strided) source points from the source's origin: the lever arm of a rotation.
double rms_range(const LevelCloud& source, std::size_t stride) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < source.size(); i += std::max<std::size_t>(stride, 1), ++n)
    sum += source.points[i].cast<double>().squaredNorm();
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 1.0;
}

}  // namespace

GaussNewtonResult align_gauss_newton(const LevelCloud& target, const LevelCloud& source,
                                     const formats::Pose3& guess, const GaussNewtonParams& params) {
  GaussNewtonResult out;
  out.T_target_source = guess;
  if (!target.grid || target.size() < 6 || source.size() < 6) return out;
  DegeneracyConfig degeneracy = params.degeneracy;
  if (degeneracy.length_m <= 0.0) degeneracy.length_m = std::max(rms_range(source, params.source_stride), 0.1);
  const bool project = degeneracy.min_eigenvalue_ratio > 0.0;
  if (!project) degeneracy.min_eigenvalue_ratio = DegeneracyConfig{}.min_eigenvalue_ratio;  // still reported
  formats::Pose3 T = guess;
  double previous_cost = 0.0;
  for (int it = 0; it < params.max_iterations; ++it) {
    const Normal n = linear_system(target, source, T, params);
    out.iterations = it + 1;
    out.correspondences = n.count;
    if (n.count < 6) return out;
    out.information = n.H;
    const bool weighted = params.robust_scale_m > 0.0 && project;
    out.degeneracy = analyze_degeneracy(weighted ? n.H_geometry : n.H, degeneracy);
    // Levenberg-style damping: a direction the geometry does not constrain (a planar scene's
    // in-plane shift) gets no curvature of its own, and Gauss-Newton would step far along it on
    // noise; a small multiple of the largest curvature keeps such steps short.
    Matrix6d H = n.H;
    H.diagonal().array() += kDamping * std::max(H.diagonal().maxCoeff(), 1e-12);
    Vector6d d = H.ldlt().solve(-n.b);
    if (!d.allFinite()) return out;
    if (project) d = out.degeneracy.projector * d;  // no walk along what the data leaves free
    T = T * se3_exp(d);
    T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();  // stay on SO(3)
    out.T_target_source = T;
    if (params.stop_beyond_m > 0.0 || params.stop_beyond_rad > 0.0) {
      const formats::Pose3 moved = guess.inverse() * T;
      if ((params.stop_beyond_m > 0.0 && moved.translation().norm() >= params.stop_beyond_m) ||
          (params.stop_beyond_rad > 0.0 && Eigen::AngleAxisd(moved.linear()).angle() >= params.stop_beyond_rad)) {
        out.moved_beyond = true;
        return out;
      }
    }
    const bool small_step = d.head<3>().norm() < params.translation_eps_m && d.tail<3>().norm() < params.rotation_eps_rad;
    // A cost that no longer falls means the remaining steps only slide along what the geometry
    // leaves free (and lose overlap doing so): stop there.
    const double mean_cost = n.cost / static_cast<double>(n.count);
    const bool flat = it > 0 && std::abs(previous_cost - mean_cost) < kFlatCost * mean_cost;
    previous_cost = mean_cost;
    if (small_step || flat) {
      out.converged = true;
      return out;
    }
  }
  // Out of iterations: a usable pose, but not a converged one; the pair's judge decides.
  out.out_of_iterations = true;
  return out;
}

}  // namespace texgrid::pipeline::detail
