#pragma once
// The mesh pieces voxel_scene.cpp draws a voxel grid with (internal to render/): axis-aligned
// quads, greedy merging of a slice's faces into rectangles, and a plane clipped to a box.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/triangle_mesh.hpp"

namespace texgrid::render::voxel_quads {

/// A quad in the plane axis = `plane`, spanning [lo, hi] on the other two axes (index ua, va:
/// (axis + 1) % 3, (axis + 2) % 3), counter-clockwise seen from the side `dir` points to.
void add_axis_quad(TriangleMesh& mesh, int axis, int dir, float plane, Eigen::Vector2f lo, Eigen::Vector2f hi,
                   std::uint32_t material);

/// The plane through `point` across unit `normal`, clipped to the box [lo, hi], as a fan of
/// triangles counter-clockwise seen from the normal's side; returns the triangles added.
std::size_t add_clipped_plane(TriangleMesh& mesh, const Eigen::Vector3f& point, const Eigen::Vector3f& normal,
                              const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, std::uint32_t material);

/// Greedy merging of one slice's 2D label mask (dims nu x nv, u fastest) into rectangles of one
/// label: emit(label, u, v, w, h) for each; `none` labels are skipped and the mask is consumed.
template <typename Emit>
void merge_slice(std::vector<std::uint8_t>& mask, int nu, int nv, std::uint8_t none, Emit&& emit) {
  for (int v = 0; v < nv; ++v) {
    for (int u = 0; u < nu;) {
      const std::uint8_t label = mask[std::size_t(v) * nu + u];
      if (label == none) {
        ++u;
        continue;
      }
      int w = 1;
      while (u + w < nu && mask[std::size_t(v) * nu + u + w] == label) ++w;
      int h = 1;
      for (; v + h < nv; ++h) {
        const auto* row = &mask[std::size_t(v + h) * nu + u];
        if (!std::all_of(row, row + w, [&](std::uint8_t l) { return l == label; })) break;
      }
      for (int dv = 0; dv < h; ++dv) std::fill_n(&mask[std::size_t(v + dv) * nu + u], w, none);
      emit(label, u, v, w, h);
      u += w;
    }
  }
}

}  // namespace texgrid::render::voxel_quads
