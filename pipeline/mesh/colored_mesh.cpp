#include "pipeline/mesh/colored_mesh.hpp"

#include <Eigen/Geometry>

namespace texgrid::pipeline {

bool ColoredMesh::valid() const {
  if (!colors.empty() && colors.size() != vertices.size()) return false;
  const auto n = static_cast<int>(vertices.size());
  for (const auto& t : triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) return false;
  }
  return true;
}

formats::Bounds3 compute_bounds(const ColoredMesh& mesh) {
  formats::Bounds3 b;
  if (mesh.vertices.empty()) return b;
  b.min = b.max = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    b.min = b.min.cwiseMin(v);
    b.max = b.max.cwiseMax(v);
  }
  b.empty = false;
  return b;
}

double signed_volume(const ColoredMesh& mesh) {
  // Sum of the signed volumes of the tetrahedra (origin, a, b, c); divergence theorem.
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

}  // namespace texgrid::pipeline
