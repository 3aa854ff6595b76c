#include "pipeline/grid/scan_update.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>

#include "pipeline/grid/ray_traversal.hpp"

namespace texgrid::pipeline {
namespace {

enum class PointKind : std::uint8_t { kNonFinite, kOutOfBounds, kHit, kClear };

struct Endpoint {
  VoxelKey key;
  std::uint32_t index = 0;  ///< point index in the cloud
  friend bool operator<(const Endpoint& a, const Endpoint& b) {
    return a.key != b.key ? a.key < b.key : a.index < b.index;
  }
};

struct Classified {
  std::vector<Endpoint> hits, clears;
  std::vector<Eigen::Vector3d> world;  ///< points in the world frame (hits) or cut at max range (clears)
};

// Step 1: world coordinates, kind and end voxel of every point.
Classified classify_points(const formats::ColorCloud& cloud, const formats::Pose3& T, const GridConfig& config,
                           InsertStats& stats) {
  const std::size_t n = cloud.size();
  const Eigen::Vector3d origin = T.translation();
  Classified out;
  out.world.resize(n);
  std::vector<PointKind> kind(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Eigen::Vector3f& p = cloud.points[i];
      if (!p.allFinite()) {
        kind[i] = PointKind::kNonFinite;
        continue;
      }
      Eigen::Vector3d w = T * p.cast<double>();
      const double range = (w - origin).norm();
      const bool clear = config.max_range > 0.0 && range > config.max_range;
      if (clear) w = origin + (w - origin) * (config.max_range / range);
      out.world[i] = w;
      kind[i] = !key_in_range(w, config.resolution) ? PointKind::kOutOfBounds
                                                    : (clear ? PointKind::kClear : PointKind::kHit);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const Endpoint e{key_of(out.world[i], config.resolution), static_cast<std::uint32_t>(i)};
    switch (kind[i]) {
      case PointKind::kNonFinite: ++stats.nonfinite_skipped; break;
      case PointKind::kOutOfBounds: ++stats.out_of_bounds; break;
      case PointKind::kHit: out.hits.push_back(e); break;
      case PointKind::kClear: out.clears.push_back(e); ++stats.beyond_max_range; break;
    }
  }
  tbb::parallel_sort(out.hits.begin(), out.hits.end());
  tbb::parallel_sort(out.clears.begin(), out.clears.end());
  return out;
}

// Step 2: one HitVoxel per distinct end voxel: color sum and count, faces seen by its rays.
std::vector<HitVoxel> aggregate_hits(const Classified& c, const formats::ColorCloud& cloud,
                                     const Eigen::Vector3d& origin, const GridConfig& config) {
  std::vector<HitVoxel> hits;
  for (const Endpoint& e : c.hits) {
    if (hits.empty() || hits.back().key != e.key) hits.push_back({e.key, {}});
    VoxelTexture& t = hits.back().texture;
    const Eigen::Vector3d ray = c.world[e.index] - origin;
    const double length = ray.norm();
    if (length > 0.0) t.face_mask |= faces_seen(ray / length, config.face_min_cosine);
    if (cloud.has_colors()) {
      const formats::Rgb& rgb = cloud.colors[e.index];
      t.color_sum[0] += rgb.r;
      t.color_sum[1] += rgb.g;
      t.color_sum[2] += rgb.b;
      ++t.color_count;
    }
  }
  return hits;
}

// The voxels a set of rays crosses, deduplicated in an atomic bitmap over their bounding box.
class DenseVoxelSet {
 public:
  DenseVoxelSet(const VoxelKey& lo, const VoxelKey& hi)
      : lo_(lo), ny_(hi.y - lo.y + 1), nz_(hi.z - lo.z + 1), nx_(hi.x - lo.x + 1),
        words_((static_cast<std::size_t>(nx_ * ny_ * nz_) + 63) / 64, 0) {}
  void insert(const VoxelKey& k) {
    const std::size_t bit = index(k);
    const std::uint64_t mask = std::uint64_t{1} << (bit % 64);
    std::atomic_ref<std::uint64_t> word(words_[bit / 64]);
    if ((word.load(std::memory_order_relaxed) & mask) == 0) word.fetch_or(mask, std::memory_order_relaxed);
  }
  /// Removes a key (not thread-safe); keys outside the box are ignored.
  void erase(const VoxelKey& k) {
    if (k.x < lo_.x || k.y < lo_.y || k.z < lo_.z || k.x - lo_.x >= nx_ || k.y - lo_.y >= ny_ || k.z - lo_.z >= nz_) return;
    const std::size_t bit = index(k);
    words_[bit / 64] &= ~(std::uint64_t{1} << (bit % 64));
  }
  /// All members, sorted by key (x-major, as VoxelKey's ordering): count per block of words,
  /// then every block decodes its bits straight into its slice of one exactly sized vector.
  void sorted_keys(std::vector<VoxelKey>& keys) const {
    constexpr std::size_t kBlock = 4096;  // words per task
    const std::size_t blocks = (words_.size() + kBlock - 1) / kBlock;
    std::vector<std::size_t> offset(blocks + 1, 0);
    tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
      std::size_t n = 0;
      for (std::size_t w = b * kBlock; w < std::min(words_.size(), (b + 1) * kBlock); ++w) n += std::popcount(words_[w]);
      offset[b + 1] = n;
    });
    for (std::size_t b = 0; b < blocks; ++b) offset[b + 1] += offset[b];
    keys.resize(offset[blocks]);
    tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
      std::size_t out = offset[b];
      for (std::size_t w = b * kBlock; w < std::min(words_.size(), (b + 1) * kBlock); ++w) {
        for (std::uint64_t bits = words_[w]; bits != 0; bits &= bits - 1) {
          const auto i = static_cast<std::int64_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(bits)));
          keys[out++] = {lo_.x + static_cast<std::int32_t>(i / (ny_ * nz_)),
                         lo_.y + static_cast<std::int32_t>((i / nz_) % ny_), lo_.z + static_cast<std::int32_t>(i % nz_)};
        }
      }
    });
  }

 private:
  std::size_t index(const VoxelKey& k) const {
    return static_cast<std::size_t>(((std::int64_t{k.x} - lo_.x) * ny_ + (k.y - lo_.y)) * nz_ + (k.z - lo_.z));
  }
  VoxelKey lo_;
  std::int64_t ny_, nz_, nx_;
  std::vector<std::uint64_t> words_;
};

// Step 3a: the crossed voxels deduplicated in a bitmap over the rays' bounding box [lo, hi].
void misses_dense(const std::vector<Eigen::Vector3d>& targets, const Eigen::Vector3d& origin,
                  const std::vector<HitVoxel>& hits, const VoxelKey& lo, const VoxelKey& hi, double res,
                  std::vector<VoxelKey>& misses) {
  DenseVoxelSet set(lo, hi);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, targets.size(), 64), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      traverse_ray(origin, targets[i], res, [&](const VoxelKey& k) { set.insert(k); });
    }
  });
  for (const HitVoxel& h : hits) set.erase(h.key);  // hits win over misses
  set.sorted_keys(misses);
}

// Step 3b: the same set for boxes too large for a bitmap: thread-local lists, sort, unique.
void misses_sorted(const std::vector<Eigen::Vector3d>& targets, const Eigen::Vector3d& origin,
                   const std::vector<HitVoxel>& hits, double res, std::vector<VoxelKey>& misses) {
  tbb::enumerable_thread_specific<std::vector<VoxelKey>> local;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, targets.size(), 64), [&](const auto& r) {
    auto& out = local.local();
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      traverse_ray(origin, targets[i], res, [&](const VoxelKey& k) { out.push_back(k); });
    }
  });
  std::vector<VoxelKey> crossed;
  for (auto& part : local) crossed.insert(crossed.end(), part.begin(), part.end());
  tbb::parallel_sort(crossed.begin(), crossed.end());
  crossed.erase(std::unique(crossed.begin(), crossed.end()), crossed.end());
  misses.clear();
  auto h = hits.begin();
  for (const VoxelKey& k : crossed) {  // set difference: hits win over misses
    while (h != hits.end() && h->key < k) ++h;
    if (h == hits.end() || h->key != k) misses.push_back(k);
  }
}

// Step 3: trace one ray per distinct end voxel, collect the crossed voxels, drop the hits.
void trace_misses(const std::vector<Eigen::Vector3d>& targets, const Eigen::Vector3d& origin,
                  const std::vector<HitVoxel>& hits, const GridConfig& config, std::vector<VoxelKey>& misses) {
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
    misses_dense(targets, origin, hits, lo, hi, res, misses);
  } else {
    misses_sorted(targets, origin, hits, res, misses);
  }
}

}  // namespace

void compute_scan_update(const formats::ColorCloud& cloud, const formats::Pose3& T_world_sensor,
                         const GridConfig& config, ScanUpdate& update) {
  update.hits.clear();
  update.misses.clear();
  update.stats = InsertStats{};
  update.stats.points = cloud.size();
  const Eigen::Vector3d origin = T_world_sensor.translation();
  if (!key_in_range(origin, config.resolution)) {
    update.stats.out_of_bounds = cloud.size();
    return;
  }
  const Classified classified = classify_points(cloud, T_world_sensor, config, update.stats);
  update.hits = aggregate_hits(classified, cloud, origin, config);

  std::vector<Eigen::Vector3d> targets;  // one per distinct end voxel
  targets.reserve(update.hits.size() + classified.clears.size());
  for (const HitVoxel& h : update.hits) targets.push_back(center_of(h.key, config.resolution));
  for (std::size_t i = 0; i < classified.clears.size(); ++i) {
    if (i > 0 && classified.clears[i].key == classified.clears[i - 1].key) continue;
    targets.push_back(classified.world[classified.clears[i].index]);
  }
  trace_misses(targets, origin, update.hits, config, update.misses);
  update.stats.rays = targets.size();
  update.stats.voxels_hit = update.hits.size();
  update.stats.voxels_missed = update.misses.size();
}

}  // namespace texgrid::pipeline
