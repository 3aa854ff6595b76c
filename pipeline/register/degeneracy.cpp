// Eigen-analysis of a 6x6 pose information matrix and the projection of updates onto its
// well-constrained directions (see degeneracy.hpp).
#include "pipeline/register/degeneracy.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace texgrid::pipeline::detail {

DegeneracyAnalysis analyze_degeneracy(const Matrix6d& information, const DegeneracyConfig& config) {
  DegeneracyAnalysis out;
  out.length_m = config.length_m > 0.0 ? config.length_m : 1.0;
  Vector6d scale;  // scaled = S · [rho, phi]; information in scaled coordinates = S^-1 H S^-1
  scale << 1.0, 1.0, 1.0, out.length_m, out.length_m, out.length_m;
  const Matrix6d S_inv = scale.cwiseInverse().asDiagonal();
  const Matrix6d H = S_inv * (0.5 * (information + information.transpose())) * S_inv;
  if (!H.allFinite()) {
    out.degenerate = 6;
    out.projector.setZero();
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H);
  out.eigenvalues = eig.eigenvalues().cwiseMax(0.0);
  out.eigenvectors = eig.eigenvectors();
  out.smallest = out.eigenvalues[0];
  out.largest = out.eigenvalues[5];
  const double floor = config.min_eigenvalue_ratio * out.largest;
  Matrix6d kept = Matrix6d::Zero();  // U_w U_w^T in scaled coordinates
  for (int k = 0; k < 6; ++k) {
    if (out.largest <= 0.0 || out.eigenvalues[k] < floor) {
      ++out.degenerate;
      continue;
    }
    kept += out.eigenvectors.col(k) * out.eigenvectors.col(k).transpose();
  }
  out.projector = S_inv * kept * Matrix6d(scale.asDiagonal());  // back to [rho, phi]
  return out;
}

std::string describe_degenerate(const DegeneracyAnalysis& analysis) {
  std::string out;
  for (int k = 0; k < analysis.degenerate; ++k) {
    const Vector6d v = analysis.eigenvectors.col(k);
    const bool translation = v.head<3>().squaredNorm() >= v.tail<3>().squaredNorm();
    Eigen::Vector3d axis = translation ? v.head<3>() : v.tail<3>();
    axis.normalize();
    const auto largest = std::max_element(axis.data(), axis.data() + 3, [](double a, double b) { return std::abs(a) < std::abs(b); });
    if (*largest < 0.0) axis = -axis;  // one sign per direction: its largest component positive
    if (!out.empty()) out += "; ";
    out += fmt::format("{} ({:.2f}, {:.2f}, {:.2f})", translation ? "translation along" : "rotation about", axis.x(),
                       axis.y(), axis.z());
  }
  return out;
}

}  // namespace texgrid::pipeline::detail
