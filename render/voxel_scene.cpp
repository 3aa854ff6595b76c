#include "render/voxel_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/voxel_faces.hpp"
#include "render/voxel_quads.hpp"

namespace texgrid::render {
namespace {

using namespace voxel_faces;
using voxel_quads::add_axis_quad;
using voxel_quads::add_clipped_plane;

// Materials; a surface's material says how deep into its voxel it is drawn (VoxelSceneInput).
constexpr std::uint32_t kSurfaceMaterial = 0;       ///< surface_depth_voxels deep
constexpr std::uint32_t kBoundaryMaterial = 1;
constexpr std::uint32_t kBackSurfaceMaterial = 2;   ///< double_layer_depth_voxels deep
constexpr std::uint32_t kFrontSurfaceMaterial = 3;  ///< 1 - double_layer_depth_voxels deep
constexpr std::uint32_t kFaceMaterial = 4;          ///< on the voxel's face (vertical faces without vertical_depths)
constexpr std::uint32_t kFittedMaterial = 5;        ///< a voxel's fitted plane (fitted_surfaces)
constexpr std::uint32_t kFittedTwoSidedMaterial = 6;///< ... of a surface seen from both sides
constexpr std::size_t kMaterials = 7;

std::uint32_t material_of(std::uint8_t label) {
  switch (label) {
    case kSurface: return kSurfaceMaterial;
    case kBackSurface: return kBackSurfaceMaterial;
    case kFrontSurface: return kFrontSurfaceMaterial;
    case kFace: return kFaceMaterial;
    default: return kBoundaryMaterial;
  }
}

/// How deep into its voxel a face of each material is drawn [voxels], indexed by material.
std::array<double, kMaterials> material_depths(const VoxelSceneInput& input) {
  std::array<double, kMaterials> depth{};
  depth[kSurfaceMaterial] = input.surface_depth_voxels;
  depth[kBoundaryMaterial] = 0.0;
  depth[kBackSurfaceMaterial] = input.double_layer_depth_voxels;
  depth[kFrontSurfaceMaterial] = 1.0 - input.double_layer_depth_voxels;
  depth[kFaceMaterial] = 0.0;
  return depth;
}

/// The dense box of voxel states: every known voxel and one voxel of margin (unknown) on each side.
struct Box {
  VoxelIndex3 origin{}, dims{};
  std::size_t size() const { return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]); }
  /// Index of voxel k (inside the box), x fastest.
  std::size_t at(const VoxelIndex3& k) const {
    return (std::size_t(k[2] - origin[2]) * dims[1] + std::size_t(k[1] - origin[1])) * dims[0] +
           std::size_t(k[0] - origin[0]);
  }
  bool contains(const VoxelIndex3& k) const {
    for (int a = 0; a < 3; ++a)
      if (k[a] < origin[a] || k[a] >= origin[a] + dims[a]) return false;
    return true;
  }
};

/// Unknown voxels next to free ones become free, `steps` times (see VoxelSceneInput).
void dilate_free(std::vector<std::uint8_t>& states, const Box& box, int steps) {
  const std::size_t sx = 1, sy = std::size_t(box.dims[0]), sz = sy * std::size_t(box.dims[1]);
  const auto kFree = std::uint8_t(VoxelState::kFree), kUnknown = std::uint8_t(VoxelState::kUnknown);
  for (int step = 0; step < steps; ++step) {
    std::vector<std::uint8_t> next = states;
    bool changed = false;
    for (int z = 1; z + 1 < box.dims[2]; ++z)
      for (int y = 1; y + 1 < box.dims[1]; ++y)
        for (int x = 1; x + 1 < box.dims[0]; ++x) {
          const std::size_t i = std::size_t(z) * sz + std::size_t(y) * sy + std::size_t(x);
          if (states[i] != kUnknown) continue;
          if (states[i - sx] == kFree || states[i + sx] == kFree || states[i - sy] == kFree || states[i + sy] == kFree ||
              states[i - sz] == kFree || states[i + sz] == kFree)
            next[i] = kFree, changed = true;
        }
    states = std::move(next);
    if (!changed) break;
  }
}

/// Risers of horizontal surfaces. A floor at z = 0 lies on a voxel boundary: 6 mm of
/// range noise splits its points over two voxel layers, and grazing rays to farther floor points
/// carve free voxels out of both, so the floor is a patchwork of one-voxel steps and holes. The
/// camera, 19 cm above it, sees the side faces ("risers") of those patches at grazing angles, but a
/// scanner ray marks only the faces turned towards its station: a riser facing away from the
/// stations that hit its voxel reads as never observed. What the camera sees there is the
/// surface the scanner saw from above. Per voxel: its +z / -z faces that were observed and are
/// exposed (face_bit(2, ...)); a riser of such a voxel counts as observed for rays that come from that side of the surface (sample()). A table's
/// underside stays missing texture: it is no side face, and its rays come from below its top.
std::vector<std::uint8_t> horizontal_surfaces(const std::vector<SceneVoxel>& voxels, const std::vector<std::uint8_t>& states,
                                              const Box& box, std::size_t& risers) {
  const auto occupied = [&](VoxelIndex3 k, int axis, int step) {
    k[axis] += step;
    return states[box.at(k)] == std::uint8_t(VoxelState::kOccupied);
  };
  std::vector<std::uint8_t> out(voxels.size(), 0);
  risers = 0;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    const SceneVoxel& v = voxels[i];
    if (!v.has_color) continue;
    for (const int side : {+1, -1})
      if ((v.face_mask & face_bit(2, side > 0)) != 0 && !occupied(v.key, 2, side)) out[i] |= face_bit(2, side > 0);
    if (out[i] == 0) continue;
    for (int axis = 0; axis < 2; ++axis)
      for (const int side : {+1, -1})
        risers += (v.face_mask & face_bit(axis, side > 0)) == 0 && !occupied(v.key, axis, side) ? 1 : 0;
  }
  return out;
}

/// Why `input` cannot be drawn, or nothing.
std::optional<Error> input_error(const VoxelSceneInput& input) {
  if (!(input.resolution > 0.0)) return BadInput(fmt::format("voxel scene: resolution {} is not positive", input.resolution));
  if (input.occupied.empty()) return BadInput("voxel scene: the grid has no occupied voxel");
  // A caller built against an older VoxelSceneInput (a stale binary) hands in whatever lies past
  // its struct: unchecked, that could ask for billions of dilation steps.
  for (const double d : {input.surface_depth_voxels, input.double_layer_depth_voxels})
    if (!(d >= 0.0 && d <= 1.0)) return BadInput(fmt::format("voxel scene: face depth {} voxels is outside [0, 1]", d));
  if (!(input.surface_overlap_voxels >= 0.0 && input.surface_overlap_voxels <= 0.5))
    return BadInput(fmt::format("voxel scene: surface overlap {} voxels is outside [0, 0.5]", input.surface_overlap_voxels));
  if (input.free_dilation_voxels < 0 || input.free_dilation_voxels > kMaxFreeDilation)
    return BadInput(fmt::format("voxel scene: free_dilation_voxels {} is outside [0, {}]", input.free_dilation_voxels,
                                kMaxFreeDilation));
  return std::nullopt;
}

/// The dense box over every known voxel, one voxel of margin (unknown) on each side; fails above
/// 2^31 voxels.
Result<Box> bounding_box(const VoxelSceneInput& input) {
  VoxelIndex3 lo{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::max(),
                 std::numeric_limits<std::int32_t>::max()};
  VoxelIndex3 hi{std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::min(),
                 std::numeric_limits<std::int32_t>::min()};
  const auto grow = [&](const VoxelIndex3& k) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], k[a]), hi[a] = std::max(hi[a], k[a]);
  };
  for (const auto& v : input.occupied) grow(v.key);
  for (const auto& k : input.free) grow(k);
  Box box;
  double volume = 1.0;
  for (int a = 0; a < 3; ++a) {
    box.origin[a] = lo[a] - 1;
    box.dims[a] = hi[a] - lo[a] + 3;
    volume *= box.dims[a];
  }
  if (volume > double(std::numeric_limits<std::int32_t>::max()))
    return BadInput(fmt::format("voxel scene: bounding box of {:.0f} voxels is too large", volume));
  return box;
}

/// Per box voxel: its state, and the index of its occupied voxel in input.occupied (-1: none).
struct DenseStates {
  std::vector<std::uint8_t> states;
  std::vector<std::int32_t> occupied_index;
};

/// The input's free and occupied voxels in the box, free space then dilated; fails on a key
/// that appears twice.
Result<DenseStates> dense_states(const VoxelSceneInput& input, const Box& box) {
  DenseStates out{std::vector<std::uint8_t>(box.size(), std::uint8_t(VoxelState::kUnknown)),
                  std::vector<std::int32_t>(box.size(), -1)};
  for (const auto& k : input.free) out.states[box.at(k)] = std::uint8_t(VoxelState::kFree);
  for (std::size_t i = 0; i < input.occupied.size(); ++i) {
    const std::size_t j = box.at(input.occupied[i].key);
    if (out.occupied_index[j] >= 0) {
      const auto& k = input.occupied[i].key;
      return BadInput(fmt::format("voxel scene: voxel ({}, {}, {}) appears twice", k[0], k[1], k[2]));
    }
    out.occupied_index[j] = std::int32_t(i);
    out.states[j] = std::uint8_t(VoxelState::kOccupied);
  }
  dilate_free(out.states, box, input.free_dilation_voxels);
  return out;
}

/// The voxels drawn as their fitted plane (fitted_surfaces): those with one and an exposed face.
struct FittedVoxels {
  std::vector<std::uint32_t> voxels;  ///< indices into input.occupied
  std::vector<std::uint8_t> at;       ///< per box voxel: 1 when drawn as a plane; empty without fitted_surfaces
};

FittedVoxels fitted_voxels(const VoxelSceneInput& input, const Box& box, const std::vector<std::uint8_t>& states) {
  FittedVoxels out;
  out.at.assign(input.fitted_surfaces ? box.size() : 0, 0);
  for (std::size_t i = 0; input.fitted_surfaces && i < input.occupied.size(); ++i) {
    const SceneVoxel& v = input.occupied[i];
    if (!v.has_surface) continue;
    bool exposed = false;
    for (int axis = 0; axis < 3 && !exposed; ++axis)
      for (const int dir : {+1, -1})
        exposed = exposed || states[box.at(step(v.key, axis, dir))] != std::uint8_t(VoxelState::kOccupied);
    if (!exposed) continue;
    out.voxels.push_back(std::uint32_t(i));
    out.at[box.at(v.key)] = 1;
  }
  return out;
}

/// The cube faces: per axis and direction, per slice of the box, label the faces, merge them into
/// rectangles and add those as quads, each `depth_voxels` of its material into its voxel.
void add_face_quads(TriangleMesh& mesh, VoxelSceneStats& stats, const VoxelSceneInput& input, const Box& box,
                    const std::vector<std::uint8_t>& states, const FittedVoxels& fitted,
                    const std::array<double, kMaterials>& depth_voxels) {
  const auto occupied = [&](const VoxelIndex3& k) {
    return box.contains(k) && states[box.at(k)] == std::uint8_t(VoxelState::kOccupied);
  };
  const float res = float(input.resolution);
  std::vector<std::uint8_t> mask;
  for (int axis = 0; axis < 3; ++axis) {
    const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
    const int nu = box.dims[ua], nv = box.dims[va];
    mask.resize(std::size_t(nu) * nv);
    for (int dir : {+1, -1}) {
      for (int s = 1; s + 1 < box.dims[axis]; ++s) {  // the margin voxels are unknown: no faces of their own
        std::fill(mask.begin(), mask.end(), kNone);
        bool any = false;
        for (int v = 0; v < nv; ++v) {
          for (int u = 0; u < nu; ++u) {
            VoxelIndex3 k{};
            k[axis] = box.origin[axis] + s, k[ua] = box.origin[ua] + u, k[va] = box.origin[va] + v;
            const VoxelIndex3 n = step(k, axis, dir);
            const auto self = VoxelState(states[box.at(k)]), other = VoxelState(states[box.at(n)]);
            std::uint8_t label = kNone;
            if (self == VoxelState::kOccupied && other != VoxelState::kOccupied) {
              ++stats.exposed_faces;
              const bool drawn_as_plane = !fitted.at.empty() && fitted.at[box.at(k)] != 0;  // add_fitted_planes
              if (drawn_as_plane) label = kNone;
              else if (joins_layers(k, axis, dir, input.surface_steps, input.vertical_depths, occupied)) ++stats.joined_faces;
              else label = surface_label(k, axis, dir, input.surface_steps, input.vertical_depths, occupied);
            }
            if (self == VoxelState::kFree && other == VoxelState::kUnknown) label = kBoundary;
            if (label == kBoundary) ++stats.boundary_faces;
            mask[std::size_t(v) * nu + u] = label;
            any = any || label != kNone;
          }
        }
        if (!any) continue;
        const float face = float(box.origin[axis] + s + (dir > 0 ? 1 : 0)) * res;
        voxel_quads::merge_slice(mask, nu, nv, kNone, [&](std::uint8_t label, int u, int v, int w, int h) {
          const float plane = face - float(dir * depth_voxels[material_of(label)]) * res;
          add_axis_quad(mesh, axis, dir, plane, {float(box.origin[ua] + u) * res, float(box.origin[va] + v) * res},
                        {float(box.origin[ua] + u + w) * res, float(box.origin[va] + v + h) * res}, material_of(label));
          ++stats.quads;
        });
      }
    }
  }
}

/// The fitted voxels' planes, each clipped to its voxel grown by surface_overlap_voxels; returns
/// the voxel (index into input.occupied) of each triangle added.
std::vector<std::uint32_t> add_fitted_planes(TriangleMesh& mesh, VoxelSceneStats& stats, const VoxelSceneInput& input,
                                             const FittedVoxels& fitted) {
  std::vector<std::uint32_t> fitted_voxel;
  const float res = float(input.resolution);
  const Eigen::Vector3f overlap = Eigen::Vector3f::Constant(float(input.surface_overlap_voxels) * res);
  for (const std::uint32_t i : fitted.voxels) {
    const SceneVoxel& v = input.occupied[i];
    const Eigen::Vector3f corner = Eigen::Vector3f(float(v.key[0]), float(v.key[1]), float(v.key[2])) * res;
    const std::size_t added = add_clipped_plane(
        mesh, Eigen::Vector3f(v.surface_point[0], v.surface_point[1], v.surface_point[2]),
        Eigen::Vector3f(v.surface_normal[0], v.surface_normal[1], v.surface_normal[2]).normalized(), corner - overlap,
        corner + Eigen::Vector3f::Constant(res) + overlap, v.surface_both_sides ? kFittedTwoSidedMaterial : kFittedMaterial);
    fitted_voxel.insert(fitted_voxel.end(), added, i);
    ++stats.fitted_surfaces;
  }
  return fitted_voxel;
}

/// The scene's materials, indexed by material id.
std::vector<Material> scene_materials(const VoxelSceneInput& input) {
  std::vector<Material> materials(kMaterials);
  materials[kSurfaceMaterial].name = "voxel surface";
  materials[kBoundaryMaterial].name = "free/unknown boundary";
  materials[kBackSurfaceMaterial].name = "voxel surface, outer of two layers";
  materials[kFrontSurfaceMaterial].name = "voxel surface, inner of two layers";
  materials[kFaceMaterial].name = "voxel face";
  materials[kFittedMaterial].name = "voxel's fitted surface";
  materials[kFittedTwoSidedMaterial].name = "voxel's fitted surface, seen from both sides";
  for (const std::uint32_t m : {kSurfaceMaterial, kBackSurfaceMaterial, kFrontSurfaceMaterial, kFaceMaterial})
    materials[m].one_sided = input.one_sided_faces;  // VoxelSceneInput
  return materials;
}

}  // namespace

std::optional<std::size_t> VoxelScene::dense_index(const VoxelIndex3& key) const {
  std::size_t index = 0, stride = 1;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t k = std::int64_t(key[a]) - origin_[a];
    if (k < 0 || k >= dims_[a]) return std::nullopt;
    index += std::size_t(k) * stride;
    stride *= std::size_t(dims_[a]);
  }
  return index;
}

VoxelState VoxelScene::state(const VoxelIndex3& key) const {
  const auto i = dense_index(key);
  return i ? VoxelState(states_[*i]) : VoxelState::kUnknown;
}

Result<VoxelScene> VoxelScene::build(const VoxelSceneInput& input) {
  if (auto error = input_error(input)) return *error;
  auto box = bounding_box(input);
  if (!box) return box.error();
  auto dense = dense_states(input, *box);
  if (!dense) return dense.error();
  const FittedVoxels fitted = fitted_voxels(input, *box, dense->states);
  const std::array<double, kMaterials> depth_voxels = material_depths(input);
  TriangleMesh mesh;
  VoxelSceneStats stats;
  add_face_quads(mesh, stats, input, *box, dense->states, fitted, depth_voxels);
  const std::size_t first_fitted_triangle = mesh.triangles.size();
  std::vector<std::uint32_t> fitted_voxel = add_fitted_planes(mesh, stats, input, fitted);
  auto triangles = TriangleScene::build(std::move(mesh), scene_materials(input));
  if (!triangles) return triangles.error();
  VoxelScene scene(std::move(*triangles));
  scene.resolution_ = input.resolution;
  scene.depth_voxels_ = depth_voxels;
  scene.origin_ = box->origin, scene.dims_ = box->dims;
  scene.states_ = std::move(dense->states);
  scene.occupied_index_ = std::move(dense->occupied_index);
  scene.voxels_ = input.occupied;
  scene.first_fitted_triangle_ = first_fitted_triangle;
  scene.fitted_voxel_ = std::move(fitted_voxel);
  scene.horizontal_ = horizontal_surfaces(scene.voxels_, scene.states_, *box, stats.riser_faces);
  scene.stats_ = stats;
  return scene;
}

bool VoxelScene::enters_known_space(const Hit& hit, const Eigen::Vector3f& ray_direction) const {
  if (!hit.valid() || hit.material != kBoundaryMaterial) return false;
  // Boundary quads are counter-clockwise seen from the unknown side: their normal points into it.
  return outward_normal(hit).dot(ray_direction) < 0.0f;
}

Eigen::Vector3f VoxelScene::outward_normal(const Hit& hit) const {
  const auto& mesh = scene_.mesh();
  const Eigen::Vector3i& t = mesh.triangles[hit.triangle];
  return (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
}

PixelSample VoxelScene::sample(const Hit& hit, const Eigen::Vector3f& ray_direction) const {
  PixelSample out;
  if (!hit.valid() || hit.material == kBoundaryMaterial) return out;
  if (hit.material == kFittedMaterial || hit.material == kFittedTwoSidedMaterial) {
    // Observed from its front, the side the scanner saw (a two-sided one from either side); its
    // back, like a cube face never seen (a table's underside), is missing texture.
    const SceneVoxel& voxel = voxels_[fitted_voxel_[hit.triangle - first_fitted_triangle_]];
    const bool front = outward_normal(hit).dot(ray_direction) < 0.0f || hit.material == kFittedTwoSidedMaterial;
    out.cls = PixelClass::kMissingTexture;
    if (!voxel.has_color || voxel.face_mask == 0 || !front) return out;
    out.cls = PixelClass::kTextured;
    out.rgb = voxel.rgb;
    return out;
  }
  // The hit lies on a face's plane, drawn `depth` voxels into the voxel: (0.5 - depth) voxels
  // against the normal (which faces the ray's origin) is the voxel's centre, and the face seen is
  // the one whose outward normal is n.
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(hit.normal[a]) > std::abs(hit.normal[axis])) axis = a;
  const bool positive = hit.normal[axis] > 0.0f;
  out.cls = PixelClass::kMissingTexture;
  const double depth = depth_voxels_[hit.material];
  Eigen::Vector3d p = hit.position.cast<double>();
  p[axis] -= (positive ? 1.0 : -1.0) * (0.5 - depth) * resolution_;
  const VoxelIndex3 key{std::int32_t(std::floor(p.x() / resolution_)), std::int32_t(std::floor(p.y() / resolution_)),
                        std::int32_t(std::floor(p.z() / resolution_))};
  const auto i = dense_index(key);
  if (!i || occupied_index_[*i] < 0) return out;  // float round-off at a rectangle's edge
  const std::size_t v = std::size_t(occupied_index_[*i]);
  const SceneVoxel& voxel = voxels_[v];
  if (!voxel.has_color) return out;
  bool observed = (voxel.face_mask & face_bit(axis, positive)) != 0;
  if (!observed && axis != 2 && ray_direction.z() != 0.0f) {  // a riser, seen from the surface's side
    observed = (horizontal_[v] & face_bit(2, ray_direction.z() < 0.0f)) != 0;
  }
  if (!observed) return out;
  out.cls = PixelClass::kTextured;
  out.rgb = voxel.rgb;
  return out;
}

}  // namespace texgrid::render
