#pragma once
// Where voxel_scene.cpp draws an occupied voxel's exposed face (issue 8, VoxelSceneInput's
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

/// One strip that closes a concave edge (voxel_scene.cpp's skirts): faces drawn inside their voxels
/// (VoxelSceneInput's depths) leave a crack where two of them meet at a concave edge (a wall on a
/// floor: the wall's face moved into the wall, the floor's down into the floor), and rays through
/// it read as missing occupancy. Face F of voxel k towards +-axis (dir) is extended along `lat`
/// (towards `side`) by the depth the other face G, of the voxel e' in front of F's lateral
/// neighbour, is drawn at; both strips of an edge lie in the diagonal voxel k + side * lat.
struct Skirt {
  int lat = 0, side = 0;  ///< the direction F is extended in
};

/// The concave edges of voxel k's exposed face towards +-axis (dir): each lateral direction whose
/// voxel in front of the face (e') and beside k (d) are both occupied.
template <typename Occupied, typename Emit>
void concave_edges(const VoxelIndex3& k, int axis, int dir, const Occupied& occupied, Emit&& emit) {
  const VoxelIndex3 e = step(k, axis, dir);
  for (int lat = 0; lat < 3; ++lat) {
    if (lat == axis) continue;
    for (const int side : {+1, -1})
      if (occupied(step(e, lat, side)) && occupied(step(k, lat, side))) emit(Skirt{lat, side});
  }
}

}  // namespace texgrid::render::voxel_faces
