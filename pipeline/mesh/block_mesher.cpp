// Blocky voxel surface: exposed faces, merged into same-color rectangles per slice (greedy meshing).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstdint>
#include <tuple>

#include "pipeline/mesh/voxel_index.hpp"
#include "pipeline/mesh/voxel_mesher.hpp"

namespace texgrid::pipeline {
namespace {

/// One exposed voxel face in the frame of its direction: slice `layer` along the axis, (u, v) in
/// the slice, color packed as 0xRRGGBB + 1 so that 0 means "no face".
struct ExposedFace {
  int layer, u, v;
  std::uint32_t color;
};

/// A merged rectangle of faces: [u, u + w) x [v, v + h) in slice `layer`.
struct FaceRect {
  int layer, u, v, w, h;
  std::uint32_t color;
};

std::uint32_t pack(const formats::Rgb& c) {
  return ((static_cast<std::uint32_t>(c.r) << 16) | (static_cast<std::uint32_t>(c.g) << 8) | c.b) + 1;
}

formats::Rgb unpack(std::uint32_t packed) {
  const std::uint32_t c = packed - 1;
  return {static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8), static_cast<std::uint8_t>(c)};
}

/// Exposed faces of all voxels in direction sign * e_axis, sorted by (layer, v, u).
std::vector<ExposedFace> exposed_faces(const mesh_detail::VoxelIndex& index, int axis, int sign) {
  const auto& voxels = index.set().voxels;
  std::vector<std::uint8_t> exposed(voxels.size(), 0);
  tbb::parallel_for(std::size_t{0}, voxels.size(), [&](std::size_t i) {
    formats::VoxelKey neighbour = voxels[i].key;
    neighbour[axis] += sign;
    exposed[i] = index.occupied(neighbour) ? 0 : 1;
  });
  const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
  std::vector<ExposedFace> faces;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    if (!exposed[i]) continue;
    const auto& k = voxels[i].key;
    faces.push_back({k[axis], k[u_axis], k[v_axis], pack(voxels[i].color)});
  }
  std::sort(faces.begin(), faces.end(), [](const ExposedFace& a, const ExposedFace& b) {
    return std::tie(a.layer, a.v, a.u) < std::tie(b.layer, b.v, b.u);
  });
  return faces;
}

/// Faces merge when each of r, g, b differs from the rectangle's first face by at most `tolerance`.
bool similar(std::uint32_t packed, std::uint32_t seed, int tolerance) {
  if (packed == 0) return false;
  if (tolerance == 0 || packed == seed) return packed == seed;
  const formats::Rgb a = unpack(packed), b = unpack(seed);
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}

/// Mean color of the faces in [u, u + w) x [v, v + h) of a slice mask (all set), packed.
template <class Cell>
std::uint32_t mean_color(Cell&& cell, int u, int v, int w, int h) {
  std::array<std::uint64_t, 3> sum{};
  for (int dv = 0; dv < h; ++dv) {
    for (int du = 0; du < w; ++du) {
      const formats::Rgb c = unpack(cell(u + du, v + dv));
      sum[0] += c.r, sum[1] += c.g, sum[2] += c.b;
    }
  }
  const std::uint64_t n = static_cast<std::uint64_t>(w) * h;
  const auto channel = [&](int k) { return static_cast<std::uint8_t>((sum[k] + n / 2) / n); };
  return pack({channel(0), channel(1), channel(2)});
}

/// Greedy meshing of one slice's faces (all with the same layer): grow each rectangle along u,
/// then along v while the whole row matches (colors within `tolerance` of the first face; the
/// rectangle gets their mean). Without `greedy`, one rectangle per face.
std::vector<FaceRect> merge_slice(const ExposedFace* begin, const ExposedFace* end, bool greedy, int tolerance) {
  std::vector<FaceRect> rects;
  if (!greedy) {
    for (const ExposedFace* f = begin; f != end; ++f) rects.push_back({f->layer, f->u, f->v, 1, 1, f->color});
    return rects;
  }
  int u_min = begin->u, u_max = begin->u, v_min = begin->v, v_max = begin->v;
  for (const ExposedFace* f = begin; f != end; ++f) {
    u_min = std::min(u_min, f->u), u_max = std::max(u_max, f->u);
    v_min = std::min(v_min, f->v), v_max = std::max(v_max, f->v);
  }
  const int width = u_max - u_min + 1, height = v_max - v_min + 1;
  std::vector<std::uint32_t> mask(static_cast<std::size_t>(width) * height, 0);
  auto cell = [&](int u, int v) -> std::uint32_t& { return mask[static_cast<std::size_t>(v) * width + u]; };
  for (const ExposedFace* f = begin; f != end; ++f) cell(f->u - u_min, f->v - v_min) = f->color;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::uint32_t color = cell(u, v);
      if (color == 0) continue;
      const auto matches = [&](std::uint32_t c) { return similar(c, color, tolerance); };
      int w = 1;
      while (u + w < width && matches(cell(u + w, v))) ++w;
      int h = 1;
      while (v + h < height && std::all_of(&cell(u, v + h), &cell(u, v + h) + w, matches)) ++h;
      const std::uint32_t mean = tolerance == 0 ? color : mean_color(cell, u, v, w, h);
      for (int dv = 0; dv < h; ++dv) std::fill(&cell(u, v + dv), &cell(u, v + dv) + w, 0u);
      rects.push_back({begin->layer, u + u_min, v + v_min, w, h, mean});
      u += w - 1;
    }
  }
  return rects;
}

/// All merged rectangles of one direction, slices processed in parallel, kept in slice order.
std::vector<FaceRect> merge_direction(const std::vector<ExposedFace>& faces, bool greedy, int tolerance) {
  std::vector<std::pair<std::size_t, std::size_t>> slices;  // [first, last) per layer
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].layer == faces[i].layer) ++j;
    slices.emplace_back(i, j);
    i = j;
  }
  std::vector<std::vector<FaceRect>> per_slice(slices.size());
  tbb::parallel_for(std::size_t{0}, slices.size(), [&](std::size_t s) {
    per_slice[s] = merge_slice(faces.data() + slices[s].first, faces.data() + slices[s].second, greedy, tolerance);
  });
  std::vector<FaceRect> rects;
  for (auto& slice : per_slice) rects.insert(rects.end(), slice.begin(), slice.end());
  return rects;
}

/// Appends a rectangle as a quad facing sign * e_axis (counter-clockwise seen from that side).
void add_rect(const VoxelSet& set, int axis, int sign, const FaceRect& r, ColoredMesh& mesh) {
  const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
  const double plane = r.layer + (sign > 0 ? 1 : 0);
  std::array<std::array<int, 2>, 4> uv = {{{r.u, r.v}, {r.u + r.w, r.v}, {r.u + r.w, r.v + r.h}, {r.u, r.v + r.h}}};
  if (sign < 0) std::swap(uv[1], uv[3]);  // e_u x e_v = e_axis: reverse the winding for -e_axis
  const auto first = static_cast<int>(mesh.vertices.size());
  const formats::Rgb color = unpack(r.color);
  for (const auto& [u, v] : uv) {
    Eigen::Vector3d p;
    p[axis] = plane, p[u_axis] = u, p[v_axis] = v;
    mesh.vertices.push_back((set.origin + set.resolution * p).cast<float>());
    mesh.colors.push_back(color);
  }
  mesh.triangles.emplace_back(first, first + 1, first + 2);
  mesh.triangles.emplace_back(first, first + 2, first + 3);
}

}  // namespace

MeshResult mesh_blocks(const VoxelSet& voxels, const BlockMeshConfig& config) {
  MeshResult result;
  result.stats.voxels = voxels.voxels.size();
  const mesh_detail::VoxelIndex index(voxels);
  for (int axis = 0; axis < 3; ++axis) {
    for (const int sign : {-1, 1}) {
      const std::vector<ExposedFace> faces = exposed_faces(index, axis, sign);
      result.stats.exposed_faces += faces.size();
      const int tolerance = std::clamp(config.color_tolerance, 0, 255);
      for (const FaceRect& r : merge_direction(faces, config.greedy, tolerance)) add_rect(voxels, axis, sign, r, result.mesh);
    }
  }
  result.stats.triangles = result.mesh.num_triangles();
  return result;
}

}  // namespace texgrid::pipeline
