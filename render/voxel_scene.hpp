#pragma once
// An Embree scene built from a frozen textured voxel grid (the seed paper's "camera simulator",
// section V-B): the exposed faces of the occupied voxels, coplanar neighbours merged into
// rectangles (greedy meshing), plus the faces where known-free space meets unknown space.
//
// Unknown-space test: instead of marching every camera ray through the voxels with a DDA
// up to its hit, the scene also holds the free|unknown boundary faces as a second material. A ray
// starting in known space that would pass through an unknown voxel before reaching an occupied face
// must first cross such a boundary face, so "the first hit is a boundary face" is the same test as
// the DDA, at the cost of one Embree intersection. Rays that hit nothing left the mapped region.
// A camera that stands in unknown space itself (a map built from few views) would see nothing but
// missing occupancy; so a ray that crosses a boundary face from the unknown side (entering known
// space) is continued past it (render_voxels recasts it): only unknown space met after the ray
// entered the mapped space counts, as a DDA that starts flagging at the first known voxel would.
//
// render/ does not see pipeline/: the grid arrives as the plain VoxelSceneInput below.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "formats/status.hpp"
#include "formats/voxel_key.hpp"
#include "render/triangle_scene.hpp"

namespace texgrid::render {

using VoxelIndex3 = formats::VoxelKey;  ///< voxel (x, y, z) spans [x, x + 1) * resolution

/// Face bits, the same order as pipeline::Face: +x, -x, +y, -y, +z, -z.
inline constexpr std::uint8_t face_bit(int axis, bool positive) {
  return static_cast<std::uint8_t>(1u << (2 * axis + (positive ? 0 : 1)));
}

struct SceneVoxel {
  VoxelIndex3 key{};
  std::array<std::uint8_t, 3> rgb{};  ///< mean color, valid when has_color
  bool has_color = false;
  std::uint8_t face_mask = 0;         ///< faces seen while mapping (face_bit)
  /// The plane fitted to the voxel's points (pipeline::fit_surface), used with fitted_surfaces.
  bool has_surface = false;
  std::array<float, 3> surface_point{};   ///< [m] the points' mean
  std::array<float, 3> surface_normal{};  ///< unit, towards the side the scanner saw
  bool surface_both_sides = false;        ///< seen from both sides: its back is textured too
};

struct VoxelSceneInput {
  double resolution = 0.05;               ///< [m] voxel edge
  std::vector<SceneVoxel> occupied;       ///< keys unique
  std::vector<VoxelIndex3> free;          ///< known-free voxels; everything else not occupied is unknown
  /// Unknown voxels within this many steps (6-neighbourhood) of free space count as free for the
  /// unknown-space test: scans mark free space along sparse rays, and the gaps between far rays
  /// would otherwise turn most of a view into missing occupancy. 0: the grid as it is.
  int free_dilation_voxels = 2;  ///< in [0, kMaxFreeDilation]
  /// Where an exposed face is drawn, as a depth into its voxel [voxels], in [0, 1]: a voxel only
  /// says that a surface lies somewhere inside it, and its outer faces lie towards the viewer
  /// (figures in docs/experiments.md, "Where a voxel's faces are drawn"). A lone layer is drawn
  /// surface_depth_voxels deep (0.5: unbiased for a surface anywhere in its voxel).
  /// A surface near a voxel boundary (the lab's floor at z = 0) spreads its range noise over two
  /// layers: stacked, it lies about on their shared boundary, double_layer_depth_voxels deep into
  /// the outer one. With surface_steps, a patchwork of the two layers (one-voxel steps) counts as
  /// well: the outer layer drawn that deep, the inner one 1 minus that, the side faces that joined
  /// them dropped. bench/camera_landscape_bench measures the variants.
  double surface_depth_voxels = 0.5;
  double double_layer_depth_voxels = 1.0;
  /// Off by default: the surfaces come closer to the truth and the lab loop tracks better in the
  /// mean, but a sparser map tracks worse (docs/experiments.md, "Where a voxel's faces are drawn").
  bool surface_steps = false;
  bool vertical_depths = false;  ///< the depths for vertical faces too (else floor, ceiling and tops only)
  /// Rays pass through a surface face met from behind. Faces drawn inside their voxels no longer
  /// close every voxel (a lone voxel's bottom drawn half a voxel up lies above its top drawn on a
  /// layer boundary); and on the voxels' own faces, rays that slipped into a voxel (the camera in
  /// one, a crack between merged rectangles) read as missing texture. false: two-sided.
  bool one_sided_faces = true;
  /// 0 / 0 / false / false / false: the voxels' own faces.
  ///
  /// Surfaces inside voxels: each occupied voxel with a fitted surface (SceneVoxel::has_surface)
  /// and an exposed face is drawn as its plane, through the mean of its points across the fitted
  /// normal, clipped to the voxel grown by surface_overlap_voxels on every side (the overlap closes
  /// the cracks between neighbouring planes of one noisy surface), instead of its cube faces;
  /// voxels without one keep the cube path above. The planes are two-sided: met from behind (the
  /// side the scanner never saw, e.g. a table's underside) they read as missing texture, unless
  /// seen from both sides (SceneVoxel::surface_both_sides). Off by default until it also holds on the
  /// real-image tests (figures in docs/experiments.md, "Surfaces inside voxels"). false: the cube
  /// path only.
  bool fitted_surfaces = false;
  double surface_overlap_voxels = 0.15;  ///< in [0, 0.5]
};
inline constexpr int kMaxFreeDilation = 16;

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// What a camera ray sees (the paper's Fig. 7 classes).
enum class PixelClass : std::uint8_t {
  kTextured = 0,          ///< an observed face of a colored voxel
  kMissingTexture = 1,    ///< an occupied voxel's face never observed (or a voxel without color)
  kMissingOccupancy = 2,  ///< the ray left the map or entered unknown space first
};

struct PixelSample {
  PixelClass cls = PixelClass::kMissingOccupancy;
  std::array<std::uint8_t, 3> rgb{};  ///< valid when cls == kTextured
};

struct VoxelSceneStats {
  std::size_t exposed_faces = 0;   ///< occupied-voxel faces not covered by another occupied voxel
  std::size_t boundary_faces = 0;  ///< free|unknown faces
  std::size_t quads = 0;           ///< after merging
  std::size_t riser_faces = 0;     ///< unobserved exposed side faces of voxels on a horizontal surface (sample())
  std::size_t joined_faces = 0;    ///< exposed faces not drawn: they joined two layers of one surface
  std::size_t fitted_surfaces = 0; ///< voxels drawn as their fitted plane (fitted_surfaces)
};

class VoxelScene {
 public:
  /// Fails (kBadInput) on a non-positive resolution, no occupied voxel, a free dilation outside
  /// [0, kMaxFreeDilation], a duplicate key or a bounding box over 2^31 voxels.
  static Result<VoxelScene> build(const VoxelSceneInput& input);

  double resolution() const { return resolution_; }
  const TriangleScene& triangles() const { return scene_; }
  const VoxelSceneStats& stats() const { return stats_; }
  VoxelState state(const VoxelIndex3& key) const;
  /// The class and color of a hit of `scene_` by a ray of `ray_direction` (invalid hit: missing
  /// occupancy). A face counts as observed when it was seen while mapping, or when it is a riser
  /// (side face) of a voxel whose top (bottom) was seen and is exposed and the ray comes down (up)
  /// onto it: the patchy layers of a floor on a voxel boundary (voxel_scene.cpp).
  PixelSample sample(const Hit& hit, const Eigen::Vector3f& ray_direction) const;
  /// Whether the hit is a free|unknown face crossed from the unknown side (into known space).
  bool enters_known_space(const Hit& hit, const Eigen::Vector3f& ray_direction) const;

 private:
  VoxelScene(TriangleScene scene) : scene_(std::move(scene)) {}
  std::optional<std::size_t> dense_index(const VoxelIndex3& key) const;
  Eigen::Vector3f outward_normal(const Hit& hit) const;  ///< of the quad hit (not unit length)

  TriangleScene scene_;
  double resolution_ = 0.05;
  std::array<double, 7> depth_voxels_{};    ///< per material: how deep its faces are drawn [voxels]
  VoxelIndex3 origin_{}, dims_{};           ///< dense state box (key of its first voxel, size)
  std::vector<std::uint8_t> states_;        ///< VoxelState per box voxel, x fastest
  std::vector<std::int32_t> occupied_index_;///< per box voxel: index into voxels_, -1 when none
  std::vector<SceneVoxel> voxels_;
  std::vector<std::uint8_t> horizontal_;    ///< per voxel: observed, exposed +z / -z faces (face_bit(2, ...))
  std::size_t first_fitted_triangle_ = 0;   ///< the fitted planes' triangles come last, ...
  std::vector<std::uint32_t> fitted_voxel_; ///< ... each with its voxel (index into voxels_)
  VoxelSceneStats stats_;
};

}  // namespace texgrid::render
