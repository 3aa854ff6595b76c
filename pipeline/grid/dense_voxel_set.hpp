#pragma once
// The voxels a set of rays crosses, deduplicated in a bitmap over their bounding box, which is
// widened to whole 8^3 blocks; z runs fastest, so 8 z-neighbours share one byte. Internal to
// scan_update.cpp.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>
#include <vector>

#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

class DenseVoxelSet {
 public:
  /// An empty set over the box [lo, hi] kept in `storage` (its earlier contents are dropped, its
  /// capacity is reused).
  DenseVoxelSet(const VoxelKey& lo, const VoxelKey& hi, std::vector<std::uint64_t>& storage)
      : lo_(VoxelBlock::origin_of(lo)), n_{(hi.x | 7) - lo_.x + 1, (hi.y | 7) - lo_.y + 1, (hi.z | 7) - lo_.z + 1},
        stride_{n_[1] * n_[2], n_[2], 1}, words_(storage) {
    words_.assign((static_cast<std::size_t>(n_[0] * n_[1] * n_[2]) + 63) / 64, 0);
  }
  const std::int64_t (&stride() const)[3] { return stride_; }
  std::int64_t index(const VoxelKey& k) const {
    return (std::int64_t{k.x} - lo_.x) * stride_[0] + (std::int64_t{k.y} - lo_.y) * stride_[1] + (k.z - lo_.z);
  }
  std::size_t word_count() const { return words_.size(); }
  /// Thread-safe insert into the shared bitmap.
  void insert(std::int64_t bit) {
    const std::uint64_t mask = std::uint64_t{1} << (bit & 63);
    std::atomic_ref<std::uint64_t> word(words_[static_cast<std::size_t>(bit >> 6)]);
    if ((word.load(std::memory_order_relaxed) & mask) == 0) word.fetch_or(mask, std::memory_order_relaxed);
  }
  /// Insert into a thread's own bitmap (no lock, no branch): for small boxes, merged by merge().
  static void insert(std::vector<std::uint64_t>& words, std::int64_t bit) {
    words[static_cast<std::size_t>(bit >> 6)] |= std::uint64_t{1} << (bit & 63);
  }
  /// ORs a thread's bitmap into the shared one (order-free, so deterministic).
  void merge(const std::vector<std::uint64_t>& words) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, words_.size(), 1 << 14), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) words_[i] |= words[i];
    });
  }
  /// Removes a key (not thread-safe); keys outside the box are ignored.
  void erase(const VoxelKey& k) {
    for (int a = 0; a < 3; ++a) {
      if (k[a] < lo_[a] || k[a] - lo_[a] >= n_[a]) return;
    }
    const std::int64_t bit = index(k);
    words_[static_cast<std::size_t>(bit >> 6)] &= ~(std::uint64_t{1} << (bit & 63));
  }
  /// The non-empty blocks, sorted by origin (each x slab of blocks in parallel into `slabs`,
  /// whose capacity is reused, then joined).
  void blocks(std::vector<VoxelBlock>& out, std::vector<std::vector<VoxelBlock>>& slabs) const {
    const std::int64_t nb[3] = {n_[0] / 8, n_[1] / 8, n_[2] / 8};
    if (slabs.size() < static_cast<std::size_t>(nb[0])) slabs.resize(static_cast<std::size_t>(nb[0]));
    for (auto& slab : slabs) slab.clear();
    tbb::parallel_for(std::int64_t{0}, nb[0], [&](std::int64_t bx) {
      for (std::int64_t by = 0; by < nb[1]; ++by) {
        for (std::int64_t bz = 0; bz < nb[2]; ++bz) {
          VoxelBlock block;
          block.origin = {lo_.x + static_cast<std::int32_t>(8 * bx), lo_.y + static_cast<std::int32_t>(8 * by),
                          lo_.z + static_cast<std::int32_t>(8 * bz)};
          if (gather(block)) slabs[static_cast<std::size_t>(bx)].push_back(block);
        }
      }
    });
    out.clear();
    for (const auto& slab : slabs) out.insert(out.end(), slab.begin(), slab.end());
  }

 private:
  /// Fills block.words from the bitmap: word x holds the 8 z-bytes of rows y = 0..7.
  bool gather(VoxelBlock& block) const {
    std::uint64_t any = 0;
    for (int x = 0; x < 8; ++x) {
      std::uint64_t word = 0;
      for (int y = 0; y < 8; ++y) {
        const std::int64_t bit = index({block.origin.x + x, block.origin.y + y, block.origin.z});
        word |= ((words_[static_cast<std::size_t>(bit >> 6)] >> (bit & 63)) & 0xffu) << (8 * y);
      }
      block.words[static_cast<std::size_t>(x)] = word;
      any |= word;
    }
    return any != 0;
  }

  VoxelKey lo_;
  std::int64_t n_[3];
  std::int64_t stride_[3];
  std::vector<std::uint64_t>& words_;
};

}  // namespace texgrid::pipeline
