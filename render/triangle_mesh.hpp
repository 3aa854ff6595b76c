#pragma once
// A triangle soup whose triangles carry a material id and whose vertices carry texture
// coordinates in metres. Built by sim/ from worlds; rendered by TriangleScene.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace texgrid::render {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;            ///< world frame [m]
  std::vector<Eigen::Vector2f> uvs;                 ///< one per vertex, texture coordinates [m]
  std::vector<Eigen::Vector3i> triangles;           ///< vertex indices, counter-clockwise from outside
  std::vector<std::uint32_t> material_ids;          ///< one per triangle, index into the material list

  std::size_t num_triangles() const { return triangles.size(); }

  /// Adds the quad p0 p1 p2 p3 (counter-clockwise seen from its front) as two triangles.
  void add_quad(const std::array<Eigen::Vector3f, 4>& p, const std::array<Eigen::Vector2f, 4>& uv,
                std::uint32_t material);

  /// Adds a box with half sizes `half` [m] centred at `center`, axes `R` (columns = box x, y, z).
  /// `face_materials` in the order -x, +x, -y, +y, -z (bottom), +z (top). Texture coordinates are
  /// the face's two in-plane box axes measured from `uv_origin`, so neighbouring boxes (the pieces
  /// of one wall) continue each other's texture.
  void add_box(const Eigen::Vector3f& center, const Eigen::Vector3f& half, const Eigen::Matrix3f& R,
               const std::array<std::uint32_t, 6>& face_materials, const Eigen::Vector3f& uv_origin);
};

}  // namespace texgrid::render
