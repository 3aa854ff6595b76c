#pragma once
// Degeneracy of a pose estimate (Zhang, Kaess and Singh, "On degeneracy of optimization-based state
// estimation problems", ICRA 2016): the eigenvectors of the Gauss-Newton Hessian J^T W J with small
// eigenvalues are directions the data hardly constrains (a planar wall's in-plane shift). An update
// is projected onto the well-constrained eigenvectors (their "solution remapping", Sec. IV), so
// noise cannot walk the pose along the others.
#include <Eigen/Core>
#include <string>

namespace texgrid::pipeline::detail {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct DegeneracyConfig {
  /// A direction is degenerate when its eigenvalue is below this fraction of the largest one
  /// (scaled information, see length_m). GICP's plane-to-plane cost gives an in-plane shift about
  /// 1e-3 of a normal shift (its plane regularisation); point-to-plane gives it none.
  double min_eigenvalue_ratio = 0.003;
  /// [m] Rotations are compared with translations as the arc they sweep at this radius (the
  /// scene's size): [rho, phi] is scaled to [rho, length_m · phi] before the eigen-analysis.
  double length_m = 1.0;
};

/// The Hessian's eigen-analysis in scaled coordinates [rho, length_m · phi].
struct DegeneracyAnalysis {
  Vector6d eigenvalues = Vector6d::Zero();    ///< ascending
  Matrix6d eigenvectors = Matrix6d::Identity();  ///< columns, unit, scaled coordinates
  int degenerate = 0;          ///< how many of the smallest eigenvalues fall under the ratio (0..6)
  double smallest = 0.0;       ///< the smallest eigenvalue [information per m²]
  double largest = 0.0;
  /// Maps an update [rho, phi] to its part along the well-constrained directions (identity when none
  /// is degenerate, zero when all are).
  Matrix6d projector = Matrix6d::Identity();
  double length_m = 1.0;
};

DegeneracyAnalysis analyze_degeneracy(const Matrix6d& information, const DegeneracyConfig& config);

/// The degenerate directions as text, e.g. "translation (0.98, -0.2, 0.01)" or "rotation about
/// (0, 0, 1)" (the dominant part of each eigenvector), joined by "; "; empty when none.
std::string describe_degenerate(const DegeneracyAnalysis& analysis);

}  // namespace texgrid::pipeline::detail
