#include "pipeline/grid/scan_update.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cstdint>

#include "pipeline/grid/dense_voxel_set.hpp"
#include "pipeline/grid/ray_traversal.hpp"

namespace texgrid::pipeline {
namespace {

enum class PointKind : std::uint8_t { kNonFinite, kOutOfBounds, kHit, kClear };

/// Point i of a cloud in the world frame, cut at max range when it lies beyond.
struct WorldPoints {
  const formats::ColorCloud& cloud;
  const formats::Pose3& T;
  const GridConfig& config;
  Eigen::Vector3d origin = T.translation();

  /// The world point and whether it was cut (a clear-only ray).
  Eigen::Vector3d operator()(std::size_t i, bool* cut = nullptr) const {
    Eigen::Vector3d w = T * cloud.points[i].cast<double>();
    const double range = (w - origin).norm();
    const bool clear = config.max_range > 0.0 && range > config.max_range;
    if (clear) w = origin + (w - origin) * (config.max_range / range);
    if (cut != nullptr) *cut = clear;
    return w;
  }
};

// Step 1: kind and end voxel of every point, into scratch.kinds / scratch.keys (world points are
// recomputed where needed: cheaper than keeping them).
void classify_points(const WorldPoints& world, ScanScratch& scratch, InsertStats& stats) {
  const std::size_t n = world.cloud.size();
  const double res = world.config.resolution;
  scratch.keys.resize(n);
  scratch.kinds.resize(n);
  VoxelKey* keys = scratch.keys.data();
  std::uint8_t* kinds = scratch.kinds.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      PointKind kind = PointKind::kNonFinite;
      if (world.cloud.points[i].allFinite()) {
        bool clear = false;
        const Eigen::Vector3d w = world(i, &clear);
        kind = !key_in_range(w, res) ? PointKind::kOutOfBounds : (clear ? PointKind::kClear : PointKind::kHit);
        if (kind != PointKind::kOutOfBounds) keys[i] = key_of(w, res);
      }
      kinds[i] = static_cast<std::uint8_t>(kind);
    }
  });
  std::size_t counts[4] = {};
  for (const std::uint8_t k : scratch.kinds) ++counts[k];
  stats.nonfinite_skipped += counts[static_cast<int>(PointKind::kNonFinite)];
  stats.out_of_bounds += counts[static_cast<int>(PointKind::kOutOfBounds)];
  stats.beyond_max_range += counts[static_cast<int>(PointKind::kClear)];
  scratch.hit_rows.clear(counts[static_cast<int>(PointKind::kHit)]);
  scratch.clear_rows.clear(counts[static_cast<int>(PointKind::kClear)]);
}

// Step 2: one HitVoxel per distinct end voxel (color sum and count, faces seen by its rays, the
// points' moments), sorted by key; each voxel sums its points in point order. Then the rays'
// ends: hit voxels' centres, and per distinct clear voxel its first point (cut at max range).
void aggregate_points(const WorldPoints& world, ScanScratch& scratch, std::vector<HitVoxel>& hits) {
  const formats::ColorCloud& cloud = world.cloud;
  const double res = world.config.resolution;
  std::vector<HitVoxel>& unsorted = scratch.unsorted_hits;
  unsorted.clear();
  scratch.targets.clear();
  std::uint64_t last = ~std::uint64_t{0};
  std::uint32_t last_row = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto kind = static_cast<PointKind>(scratch.kinds[i]);
    if (kind != PointKind::kHit) continue;
    const VoxelKey& key = scratch.keys[i];
    const std::uint64_t packed = formats::pack_voxel_key(key);
    if (packed != last) {  // neighbouring points mostly share a voxel: skip the table then
      bool inserted = false;
      last_row = scratch.hit_rows.insert(packed, &inserted);
      if (inserted) unsorted.push_back({key, {}, {}});
      last = packed;
    }
    HitVoxel& h = unsorted[last_row];
    const Eigen::Vector3d point = world(i);
    h.surface.add_point(VoxelSurface::offset_of(point, key, res));
    const Eigen::Vector3d ray = point - world.origin;
    const double length = ray.norm();
    if (length > 0.0) h.texture.face_mask |= faces_seen(ray / length, world.config.face_min_cosine);
    if (cloud.has_colors()) {
      const formats::Rgb& rgb = cloud.colors[i];
      h.texture.color_sum[0] += rgb.r;
      h.texture.color_sum[1] += rgb.g;
      h.texture.color_sum[2] += rgb.b;
      ++h.texture.color_count;
    }
  }
  auto& order = scratch.hit_order;
  order.resize(unsorted.size());
  for (std::size_t r = 0; r < unsorted.size(); ++r) order[r] = {formats::pack_voxel_key(unsorted[r].key), static_cast<std::uint32_t>(r)};
  std::sort(order.begin(), order.end());  // packed keys order as (x, y, z)
  hits.resize(unsorted.size());
  for (std::size_t j = 0; j < order.size(); ++j) hits[j] = unsorted[order[j].second];
  for (const HitVoxel& h : hits) scratch.targets.push_back(center_of(h.key, res));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (static_cast<PointKind>(scratch.kinds[i]) != PointKind::kClear) continue;
    bool inserted = false;
    scratch.clear_rows.insert(formats::pack_voxel_key(scratch.keys[i]), &inserted);
    if (inserted) scratch.targets.push_back(world(i));
  }
}

/// Rays are cast in rounds of this many, with a progress report after each.
constexpr std::size_t kRaysPerProgress = 1'000'000;

/// Runs cast(i) for every target index in parallel, in rounds of kRaysPerProgress.
template <class Cast>
void cast_rays(std::size_t count, const formats::ProgressFn& progress, Cast&& cast) {
  if (count == 0 && progress) progress(1.0);
  for (std::size_t begin = 0; begin < count; begin += kRaysPerProgress) {
    const std::size_t end = std::min(count, begin + kRaysPerProgress);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 64), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) cast(i);
    });
    if (progress) progress(static_cast<double>(end) / static_cast<double>(count));
  }
}

/// Removes the hits (sorted by key) from blocks sorted by origin, then drops emptied blocks.
void erase_hits(const std::vector<HitVoxel>& hits, std::vector<VoxelBlock>& blocks) {
  const auto by_origin = [](const VoxelBlock& b, const VoxelKey& origin) { return b.origin < origin; };
  for (const HitVoxel& h : hits) {
    const VoxelKey origin = VoxelBlock::origin_of(h.key);
    const auto it = std::lower_bound(blocks.begin(), blocks.end(), origin, by_origin);
    if (it != blocks.end() && it->origin == origin) it->reset(VoxelBlock::offset_of(h.key));
  }
  std::erase_if(blocks, [](const VoxelBlock& b) { return b.count() == 0; });
}

/// Boxes up to this many 64-bit words (8 MiB) get a bitmap per thread: plain ORs, no atomics.
constexpr std::size_t kThreadBitmapMaxWords = std::size_t{1} << 20;

// Step 3a: the crossed voxels deduplicated in a bitmap over the rays' bounding box [lo, hi].
void misses_dense(const std::vector<Eigen::Vector3d>& targets, const Eigen::Vector3d& origin,
                  const std::vector<HitVoxel>& hits, const VoxelKey& lo, const VoxelKey& hi, double res,
                  const formats::ProgressFn& progress, ScanScratch& scratch, std::vector<VoxelBlock>& misses) {
  DenseVoxelSet set(lo, hi, scratch.bitmap);
  const std::int64_t start = set.index(key_of(origin, res));
  if (set.word_count() <= kThreadBitmapMaxWords) {  // a bitmap per thread, ORed together at the end
    auto& local = scratch.thread_bitmaps;
    for (auto& words : local) words.assign(set.word_count(), 0);  // the earlier scans' threads
    cast_rays(targets.size(), progress, [&](std::size_t i) {
      auto& words = local.local();
      if (words.size() != set.word_count()) words.assign(set.word_count(), 0);  // a thread new to this update
      traverse_ray_indexed(origin, targets[i], res, set.stride(), start,
                           [&](std::int64_t bit) { DenseVoxelSet::insert(words, bit); });
    });
    for (const auto& words : local) {
      if (words.size() == set.word_count()) set.merge(words);
    }
  } else {
    cast_rays(targets.size(), progress, [&](std::size_t i) {
      traverse_ray_indexed(origin, targets[i], res, set.stride(), start, [&](std::int64_t bit) { set.insert(bit); });
    });
  }
  for (const HitVoxel& h : hits) set.erase(h.key);  // hits win over misses
  set.blocks(misses, scratch.slabs);
}

/// A crossed voxel as (block, bit): sorting these groups each block's bits together.
struct BlockEntry {
  VoxelKey origin;
  unsigned offset = 0;
  friend auto operator<=>(const BlockEntry&, const BlockEntry&) = default;
};

// Step 3b: the same set for boxes too large for a bitmap: thread-local lists, sorted by block.
void misses_sorted(const std::vector<Eigen::Vector3d>& targets, const Eigen::Vector3d& origin,
                   const std::vector<HitVoxel>& hits, double res, const formats::ProgressFn& progress,
                   std::vector<VoxelBlock>& misses) {
  tbb::enumerable_thread_specific<std::vector<BlockEntry>> local;
  cast_rays(targets.size(), progress, [&](std::size_t i) {
    auto& out = local.local();
    traverse_ray(origin, targets[i], res, [&](const VoxelKey& k) {
      out.push_back({VoxelBlock::origin_of(k), VoxelBlock::offset_of(k)});
    });
  });
  std::vector<BlockEntry> crossed;
  for (auto& part : local) crossed.insert(crossed.end(), part.begin(), part.end());
  tbb::parallel_sort(crossed.begin(), crossed.end());
  misses.clear();
  for (const BlockEntry& e : crossed) {
    if (misses.empty() || misses.back().origin != e.origin) misses.push_back({e.origin, {}});
    misses.back().set(e.offset);
  }
  erase_hits(hits, misses);
}

// Step 3: trace one ray per distinct end voxel, collect the crossed voxels, drop the hits.
void trace_misses(const std::vector<Eigen::Vector3d>& targets, const Eigen::Vector3d& origin,
                  const std::vector<HitVoxel>& hits, const GridConfig& config, const formats::ProgressFn& progress,
                  ScanScratch& scratch, std::vector<VoxelBlock>& misses) {
  const double res = config.resolution;
  VoxelKey lo = key_of(origin, res), hi = lo;
  for (const auto& t : targets) {
    const VoxelKey k = key_of(t, res);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], k[a]);
      hi[a] = std::max(hi[a], k[a]);
    }
  }
  const double volume = double(hi.x - lo.x + 1) * double(hi.y - lo.y + 1) * double(hi.z - lo.z + 1);
  if (volume <= static_cast<double>(config.dense_dedupe_max_voxels)) {
    misses_dense(targets, origin, hits, lo, hi, res, progress, scratch, misses);
  } else {
    misses_sorted(targets, origin, hits, res, progress, misses);
  }
}

}  // namespace

std::vector<VoxelKey> ScanUpdate::miss_keys() const {
  std::vector<VoxelKey> keys;
  for (const VoxelBlock& b : misses) b.for_each([&](unsigned offset) { keys.push_back(b.key_at(offset)); });
  std::sort(keys.begin(), keys.end());
  return keys;
}

void compute_scan_update(const formats::ColorCloud& cloud, const formats::Pose3& T_world_sensor,
                         const GridConfig& config, ScanUpdate& update, const formats::ProgressFn& progress) {
  update.hits.clear();
  update.misses.clear();
  update.stats = InsertStats{};
  update.stats.points = cloud.size();
  const Eigen::Vector3d origin = T_world_sensor.translation();
  if (!key_in_range(origin, config.resolution)) {
    update.stats.out_of_bounds = cloud.size();
    if (progress) progress(1.0);
    return;
  }
  const WorldPoints world{cloud, T_world_sensor, config};
  ScanScratch& scratch = update.scratch;
  classify_points(world, scratch, update.stats);
  aggregate_points(world, scratch, update.hits);
  const std::vector<Eigen::Vector3d>& targets = scratch.targets;  // one per distinct end voxel
  trace_misses(targets, origin, update.hits, config, progress, scratch, update.misses);
  update.stats.rays = targets.size();
  update.stats.voxels_hit = update.hits.size();
  for (const VoxelBlock& b : update.misses) update.stats.voxels_missed += b.count();
}

}  // namespace texgrid::pipeline
