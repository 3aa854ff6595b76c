#pragma once
// The active voxels of OpenVDB leaves in key order (x, then y, then z) without sorting them: the
// leaves are sorted by origin (a few thousand), then each x slab of leaves is read plane by plane
// (x), each plane row by row (y), each row across the slab's leaves of that row (z), one mask
// byte per leaf row. Internal to openvdb_grid.cpp.
#include <openvdb/openvdb.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace texgrid::pipeline {

/// The leaves of `tree` sorted by origin (x, y, z), or nothing when the tree holds active tiles
/// (values that stand for whole blocks: these leaves would not list every active voxel).
template <class TreeT>
std::vector<const typename TreeT::LeafNodeType*> leaves_by_origin(const TreeT& tree) {
  using Leaf = typename TreeT::LeafNodeType;
  std::vector<const Leaf*> leaves;
  if (tree.activeTileCount() > 0) return leaves;
  leaves.reserve(tree.leafCount());
  for (auto it = tree.cbeginLeaf(); it; ++it) leaves.push_back(it.getLeaf());
  std::sort(leaves.begin(), leaves.end(), [](const Leaf* a, const Leaf* b) {
    const openvdb::Coord &p = a->origin(), &q = b->origin();
    return p.x() != q.x() ? p.x() < q.x() : (p.y() != q.y() ? p.y() < q.y() : p.z() < q.z());
  });
  return leaves;
}

/// Calls visit(leaf index, offset in the leaf) for every active voxel of `leaves` (sorted by
/// leaves_by_origin, 8^3 leaves) in increasing key order.
template <class Leaf, class Visit>
void for_each_active_in_key_order(const std::vector<const Leaf*>& leaves, Visit&& visit) {
  static_assert(Leaf::DIM == 8, "8^3 leaves: one mask word per x plane, one byte per row");
  const auto x_of = [&](std::size_t i) { return leaves[i]->origin().x(); };
  const auto y_of = [&](std::size_t i) { return leaves[i]->origin().y(); };
  for (std::size_t slab = 0; slab < leaves.size();) {
    std::size_t slab_end = slab;
    while (slab_end < leaves.size() && x_of(slab_end) == x_of(slab)) ++slab_end;
    for (unsigned x = 0; x < 8; ++x) {
      for (std::size_t row = slab; row < slab_end;) {
        std::size_t row_end = row;
        while (row_end < slab_end && y_of(row_end) == y_of(row)) ++row_end;
        for (unsigned y = 0; y < 8; ++y) {
          for (std::size_t i = row; i < row_end; ++i) {
            const std::uint64_t word = leaves[i]->getValueMask().template getWord<std::uint64_t>(x);
            for (unsigned bits = static_cast<unsigned>(word >> (8 * y)) & 0xffu; bits != 0; bits &= bits - 1) {
              visit(i, (x << 6) | (y << 3) | static_cast<unsigned>(std::countr_zero(bits)));
            }
          }
        }
        row = row_end;
      }
    }
    slab = slab_end;
  }
}

}  // namespace texgrid::pipeline
