#include "pipeline/grid/grid_part.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <map>

#include <fmt/format.h>

#include "formats/voxel_key.hpp"
#include "pipeline/grid/scan_update.hpp"

namespace texgrid::pipeline {
namespace {

std::int32_t floor_div(std::int32_t a, std::int32_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// Adds `later`'s sums to `into`'s the way successive scans add (VoxelTexture::add,
/// VoxelSurface::add); true when a cap cut them.
bool add_sums(PartVoxel& into, const VoxelTexture& texture, const VoxelSurface& surface) {
  const bool capped = (texture.color_count > 0 && into.texture.color_count + texture.color_count > VoxelTexture::kMaxColorCount) ||
                      (surface.count > 0 && into.surface.count + surface.count > VoxelSurface::kMaxPoints);
  into.texture.add(texture);
  into.surface.add(surface);
  return capped;
}

/// `earlier` then `later` (both sorted by key) as one part's voxels.
std::vector<PartVoxel> compose(const std::vector<PartVoxel>& earlier, const std::vector<PartVoxel>& later) {
  std::vector<PartVoxel> out;
  out.reserve(std::max(earlier.size(), later.size()));
  std::size_t i = 0, j = 0;
  while (i < earlier.size() || j < later.size()) {
    if (j == later.size() || (i < earlier.size() && earlier[i].key < later[j].key)) {
      out.push_back(earlier[i++]);
    } else if (i == earlier.size() || later[j].key < earlier[i].key) {
      out.push_back(later[j++]);
    } else {
      PartVoxel v = earlier[i++];
      const PartVoxel& b = later[j++];
      v.occupancy = v.occupancy.then(b.occupancy);
      v.hit = v.hit || b.hit;
      v.capped = add_sums(v, b.texture, b.surface) || v.capped || b.capped;
      out.push_back(v);
    }
  }
  return out;
}

bool same_config(const GridConfig& a, const GridConfig& b) {
  return a.resolution == b.resolution && a.max_range == b.max_range && a.prob_hit == b.prob_hit &&
         a.prob_miss == b.prob_miss && a.clamp_min == b.clamp_min && a.clamp_max == b.clamp_max &&
         a.occupied_threshold == b.occupied_threshold && a.face_min_cosine == b.face_min_cosine;
}

}  // namespace

bool TileScope::contains(const VoxelKey& key) const {
  if (tile_voxels <= 0 || count <= 1) return true;
  const auto t = [&](std::int32_t v) { return floor_div(v, tile_voxels); };
  return splitmix64(formats::pack_voxel_key(t(key.x), t(key.y), t(key.z))) % count == index;
}

std::pair<std::uint64_t, std::uint64_t> shard_scan_range(std::uint64_t count, std::uint64_t index, std::uint64_t shards) {
  return {count * index / shards, count * (index + 1) / shards};
}

GridPartBuilder::GridPartBuilder(const GridConfig& config, const TileScope& tiles) : config_(config), tiles_(tiles) {
  const OccupancyModel model(config);
  const std::int64_t lo = log_odds_units(model.clamp_min), hi = log_odds_units(model.clamp_max);
  hit_ = ClampedShift::update(log_odds_units(model.hit), lo, hi);
  miss_ = ClampedShift::update(log_odds_units(model.miss), lo, hi);
}

PartVoxel& GridPartBuilder::at(const VoxelKey& key) {
  auto [it, inserted] = voxels_.try_emplace(key);
  if (inserted) it->second.key = key;
  return it->second;
}

InsertStats GridPartBuilder::insert_scan(const formats::ColorCloud& cloud, const formats::Pose3& T_world_sensor,
                                         const formats::ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena(config_.threads > 0 ? config_.threads : tbb::task_arena::automatic);
  ScanUpdate update;
  arena.execute([&] { compute_scan_update(cloud, T_world_sensor, config_, update, progress); });
  // Each voxel gets at most one update per scan (hits and misses are disjoint), as in apply().
  for (const VoxelBlock& b : update.misses) {
    b.for_each([&](unsigned offset) {
      const VoxelKey k = b.key_at(offset);
      if (!tiles_.contains(k)) return;
      PartVoxel& v = at(k);
      v.occupancy = v.occupancy.then(miss_);
    });
  }
  for (const HitVoxel& h : update.hits) {
    if (!tiles_.contains(h.key)) continue;
    PartVoxel& v = at(h.key);
    v.occupancy = v.occupancy.then(hit_);
    v.hit = true;
    v.capped = add_sums(v, h.texture, h.surface) || v.capped;
  }
  update.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return update.stats;
}

std::vector<PartVoxel> GridPartBuilder::voxels() const {
  std::vector<PartVoxel> out;
  out.reserve(voxels_.size());
  for (const auto& [key, v] : voxels_) out.push_back(v);
  std::sort(out.begin(), out.end(), [](const PartVoxel& a, const PartVoxel& b) { return a.key < b.key; });
  return out;
}

std::size_t GridPartBuilder::memory_bytes() const {
  return voxels_.size() * (sizeof(std::pair<const VoxelKey, PartVoxel>) + 2 * sizeof(void*)) +
         voxels_.bucket_count() * sizeof(void*);
}

Result<MergedGrid> merge_grid_parts(const std::vector<GridPart>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) return BadInput("merge: no parts");
  const GridPart& first = parts.front();
  const auto where = [&](std::size_t i) { return i < names.size() ? names[i] : fmt::format("part {}", i + 1); };
  std::map<std::uint32_t, std::vector<std::size_t>> by_tile;  // tile group -> parts, by first scan
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const GridPart& p = parts[i];
    if (!same_config(p.config, first.config))
      return BadInput(where(i) + ": built with other grid parameters than " + where(0));
    if (p.scan_count != first.scan_count || p.inputs.empty() || first.inputs.empty() ||
        p.inputs.front().path != first.inputs.front().path || p.inputs.front().fnv1a64 != first.inputs.front().fnv1a64)
      return BadInput(where(i) + ": from another scan set than " + where(0));
    if (p.tiles.tile_voxels != first.tiles.tile_voxels || p.tiles.count != first.tiles.count)
      return BadInput(where(i) + ": tiled otherwise than " + where(0));
    by_tile[p.tiles.index].push_back(i);
  }
  for (std::uint32_t t = 0; t < first.tiles.count; ++t)
    if (!by_tile.count(t))
      return BadInput(fmt::format("merge: no part for tile group {}/{}", t + 1, first.tiles.count));
  MergedGrid merged;
  merged.config = first.config;
  std::vector<PartVoxel> all;
  for (auto& [tile, members] : by_tile) {
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return parts[a].scan_begin != parts[b].scan_begin ? parts[a].scan_begin < parts[b].scan_begin
                                                        : parts[a].scan_end < parts[b].scan_end;
    });
    std::uint64_t next = 0;
    std::vector<MapInput> inputs{first.inputs.front()};
    std::vector<PartVoxel> voxels;
    for (const std::size_t i : members) {
      const GridPart& p = parts[i];
      if (p.scan_begin != next)
        return BadInput(fmt::format("{}: scans {}..{} of {}, but the parts before it end at scan {}{}", where(i),
                                    p.scan_begin + 1, p.scan_end, p.scan_count, next,
                                    p.scan_begin < next ? " (overlap)" : " (gap)"));
      next = p.scan_end;
      inputs.insert(inputs.end(), p.inputs.begin() + 1, p.inputs.end());
      voxels = voxels.empty() ? p.voxels : compose(voxels, p.voxels);
    }
    if (next != first.scan_count)
      return BadInput(fmt::format("merge: tile group {}/{}: the parts end at scan {} of {}", tile + 1,
                                  first.tiles.count, next, first.scan_count));
    if (tile == by_tile.begin()->first) {
      merged.inputs = std::move(inputs);
    } else if (inputs.size() != merged.inputs.size() ||
               !std::equal(inputs.begin(), inputs.end(), merged.inputs.begin(), [](const MapInput& a, const MapInput& b) {
                 return a.path == b.path && a.fnv1a64 == b.fnv1a64;
               })) {
      return BadInput(fmt::format("merge: tile group {}/{} was built from other scan files", tile + 1, first.tiles.count));
    }
    all.insert(all.end(), voxels.begin(), voxels.end());
  }
  std::sort(all.begin(), all.end(), [](const PartVoxel& a, const PartVoxel& b) { return a.key < b.key; });
  for (std::size_t i = 1; i < all.size(); ++i)
    if (all[i].key == all[i - 1].key)
      return BadInput(fmt::format("merge: voxel ({}, {}, {}) is in two tile groups", all[i].key.x, all[i].key.y,
                                  all[i].key.z));
  merged.voxels.reserve(all.size());
  for (const PartVoxel& v : all) {
    merged.voxels.push_back({v.key, log_odds_of_units(v.occupancy(0)), v.hit, v.texture, v.surface});
    merged.capped += v.capped ? 1 : 0;
  }
  return merged;
}

}  // namespace texgrid::pipeline
