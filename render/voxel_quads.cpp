#include "render/voxel_quads.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace texgrid::render::voxel_quads {

void add_axis_quad(TriangleMesh& mesh, int axis, int dir, float plane, Eigen::Vector2f lo, Eigen::Vector2f hi,
                   std::uint32_t material) {
  const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  std::array<Eigen::Vector3f, 4> p;
  const std::array<std::pair<float, float>, 4> corners{{{lo[0], lo[1]}, {hi[0], lo[1]}, {hi[0], hi[1]}, {lo[0], hi[1]}}};
  for (int c = 0; c < 4; ++c) p[c][axis] = plane, p[c][ua] = corners[c].first, p[c][va] = corners[c].second;
  if (dir < 0) std::swap(p[1], p[3]);
  const Eigen::Vector2f z = Eigen::Vector2f::Zero();
  mesh.add_quad(p, {z, z, z, z}, material);
}

std::size_t add_clipped_plane(TriangleMesh& mesh, const Eigen::Vector3f& point, const Eigen::Vector3f& normal,
                              const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, std::uint32_t material) {
  std::vector<Eigen::Vector3f> corners(8);
  for (int c = 0; c < 8; ++c)
    corners[c] = {(c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z()};
  std::vector<Eigen::Vector3f> cut;  // where the plane crosses the box's 12 edges
  for (int c = 0; c < 8; ++c)
    for (const int bit : {1, 2, 4}) {
      if ((c & bit) != 0) continue;
      const Eigen::Vector3f& a = corners[c];
      const Eigen::Vector3f& b = corners[c | bit];
      const float da = normal.dot(a - point), db = normal.dot(b - point);
      if ((da > 0.0f) == (db > 0.0f) || da == db) continue;
      const Eigen::Vector3f x = a + (b - a) * (da / (da - db));
      const float tiny = 1e-6f * (hi - lo).norm();
      if (std::none_of(cut.begin(), cut.end(), [&](const Eigen::Vector3f& y) { return (x - y).norm() < tiny; }))
        cut.push_back(x);
    }
  if (cut.size() < 3) return 0;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  for (const auto& x : cut) centre += x;
  centre /= float(cut.size());
  const Eigen::Vector3f u = normal.unitOrthogonal(), v = normal.cross(u);  // u x v = normal
  std::sort(cut.begin(), cut.end(), [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::atan2(v.dot(a - centre), u.dot(a - centre)) < std::atan2(v.dot(b - centre), u.dot(b - centre));
  });
  const int first = int(mesh.vertices.size());
  for (const auto& x : cut) mesh.vertices.push_back(x), mesh.uvs.push_back(Eigen::Vector2f::Zero());
  for (int i = 1; i + 1 < int(cut.size()); ++i) {
    mesh.triangles.emplace_back(first, first + i, first + i + 1);
    mesh.material_ids.push_back(material);
  }
  return cut.size() - 2;
}

}  // namespace texgrid::render::voxel_quads
