#pragma once
// Where voxel_scene.cpp draws an occupied voxel's exposed face (VoxelSceneInput's
// depths): the face labels and the two-layer rules, on any `occupied(VoxelIndex3)` predicate.
#include <cstdint>

#include "render/voxel_scene.hpp"

namespace texgrid::render::voxel_faces {

/// What a face between voxel v and its neighbour in one direction is: nothing, an occupied
/// voxel's exposed face (drawn in the middle, at the back or at the front of the voxel: see
/// surface_label), or a free voxel's face towards unknown space.
enum FaceLabel : std::uint8_t { kNone = 0, kSurface = 1, kBoundary = 2, kBackSurface = 3, kFrontSurface = 4, kFace = 5 };

inline VoxelIndex3 step(VoxelIndex3 k, int axis, int by) {
  k[axis] += by;
  return k;
}

/// Where the exposed face of voxel k towards +-axis (dir) is drawn (VoxelSceneInput's depths).
/// A surface near a voxel boundary spreads over two layers: where the voxel behind the face is
/// occupied too, or where the surface is a patchwork of the two layers (a neighbour in the
/// face's plane one layer further out or deeper, with a one-voxel step), the surface lies on the
/// layers' shared boundary: the back face of the outer layer, the front face of the inner one. A
/// staircase (a slanted surface: steps both ways) and a lone layer are drawn in the middle.
template <typename Occupied>
std::uint8_t surface_label(const VoxelIndex3& k, int axis, int dir, bool steps, bool vertical, const Occupied& occupied) {
  if (axis != 2 && !vertical) return kFace;
  bool out = false, in = false;
  for (int lat = 0; steps && lat < 3; ++lat) {
    if (lat == axis) continue;
    for (const int side : {+1, -1}) {
      const VoxelIndex3 m = step(k, lat, side);  // the neighbouring column's surface: one layer out, or in
      out = out || (occupied(step(m, axis, dir)) && !occupied(step(m, axis, 2 * dir)));
      in = in || (!occupied(m) && occupied(step(m, axis, -dir)));
    }
  }
  if (in && !out) return kBackSurface;
  if (out && !in) return kFrontSurface;
  return occupied(step(k, axis, -dir)) ? kBackSurface : kSurface;
}

/// A side face (towards +-axis, dir) of voxel k on a two-layer patchwork (surface_label) that
/// joins k's back-drawn face to the neighbouring front-drawn face on the same plane: nothing to
/// draw (drawn, it would stand as a one-voxel fin on the surface, hiding what lies behind).
/// Horizontal faces are never dropped: at a floor-wall edge the floor voxel in the corner also
/// reads as one layer of the wall's patchwork, and dropping its top opened a hole in the floor.
template <typename Occupied>
bool joins_layers(const VoxelIndex3& k, int axis, int dir, bool steps, bool vertical, const Occupied& occupied) {
  if (!steps || axis == 2) return false;
  const VoxelIndex3 n = step(k, axis, dir);
  for (int b = 0; b < 3; ++b) {
    if (b == axis) continue;
    for (const int side : {+1, -1}) {
      const VoxelIndex3 m = step(n, b, -side);  // the neighbour one layer deeper along b
      if (occupied(step(k, b, side)) || !occupied(m)) continue;
      if (surface_label(k, b, side, true, vertical, occupied) == kBackSurface &&
          surface_label(m, b, side, true, vertical, occupied) == kFrontSurface)
        return true;
    }
  }
  return false;
}

}  // namespace texgrid::render::voxel_faces
