#include "render/triangle_mesh.hpp"

namespace texgrid::render {

void TriangleMesh::add_quad(const std::array<Eigen::Vector3f, 4>& p, const std::array<Eigen::Vector2f, 4>& uv,
                            std::uint32_t material) {
  const int base = static_cast<int>(vertices.size());
  for (int i = 0; i < 4; ++i) {
    vertices.push_back(p[i]);
    uvs.push_back(uv[i]);
  }
  triangles.emplace_back(base, base + 1, base + 2);
  triangles.emplace_back(base, base + 2, base + 3);
  material_ids.push_back(material);
  material_ids.push_back(material);
}

void TriangleMesh::add_box(const Eigen::Vector3f& center, const Eigen::Vector3f& half, const Eigen::Matrix3f& R,
                           const std::array<std::uint32_t, 6>& face_materials, const Eigen::Vector3f& uv_origin) {
  // Face f has normal axis n = f / 2 with sign (f % 2 ? + : -); its in-plane axes a, b keep (a, b, n)
  // right-handed for the + face and are swapped for the - face so every quad winds outward.
  constexpr std::array<std::array<int, 2>, 3> kPlane = {{{1, 2}, {0, 2}, {0, 1}}};
  for (int f = 0; f < 6; ++f) {
    const int n = f / 2;
    const float sign = (f % 2 == 1) ? 1.0f : -1.0f;
    int a = kPlane[n][0], b = kPlane[n][1];
    const Eigen::Vector3f axis_n = R.col(n), axis_a = R.col(a), axis_b = R.col(b);
    const bool flip = (axis_a.cross(axis_b).dot(axis_n) * sign) < 0.0f;
    const Eigen::Vector3f face_center = center + sign * half[n] * axis_n;
    const Eigen::Vector3f da = half[a] * axis_a, db = half[b] * axis_b;
    std::array<Eigen::Vector3f, 4> p = {face_center - da - db, face_center + da - db, face_center + da + db,
                                        face_center - da + db};
    if (flip) std::swap(p[1], p[3]);
    std::array<Eigen::Vector2f, 4> uv;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3f d = p[i] - uv_origin;
      uv[i] = Eigen::Vector2f(d.dot(axis_a), d.dot(axis_b));
    }
    add_quad(p, uv, face_materials[f]);
  }
}

}  // namespace texgrid::render
