// 2D maps from the voxels of a height band: every voxel marks the cells its footprint overlaps,
// so any map resolution works (coarser cells gather several voxel columns, finer ones share one).
#include "pipeline/floor/floor_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/floor/floor_refine.hpp"

namespace texgrid::pipeline {
namespace {

constexpr double kEps = 1e-6;

/// Cells [first, last] of an axis with `cells` cells that the voxel footprint [key, key + 1) * voxel
/// overlaps; first > last when none.
std::pair<int, int> overlapped_cells(int key, double voxel, double origin, double cell, int cells) {
  const double lo = (key * voxel - origin) / cell, hi = ((key + 1) * voxel - origin) / cell;
  const int first = std::max(0, static_cast<int>(std::floor(lo + kEps)));
  const int last = std::min(cells - 1, static_cast<int>(std::ceil(hi - kEps)) - 1);
  return {first, last};
}

/// Calls fn(cell index) for every cell of `frame` that voxel `key` covers.
template <class Fn>
void for_each_cell(const formats::Grid2D& frame, const VoxelKey& key, double voxel, Fn&& fn) {
  const auto [x0, x1] = overlapped_cells(key.x, voxel, frame.origin.x(), frame.resolution, frame.width);
  const auto [y0, y1] = overlapped_cells(key.y, voxel, frame.origin.y(), frame.resolution, frame.height);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) fn(static_cast<std::size_t>(iy) * frame.width + ix);
  }
}

/// An all-unknown map covering the xy extent of every observed voxel (occupied and free).
formats::Grid2D make_frame(const FrozenGrid& grid, double cell) {
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector2i hi = Eigen::Vector2i::Constant(std::numeric_limits<int>::min());
  const auto extend = [&](const VoxelKey& k) {
    lo = lo.cwiseMin(Eigen::Vector2i(k.x, k.y));
    hi = hi.cwiseMax(Eigen::Vector2i(k.x, k.y));
  };
  for (const auto& v : grid.occupied()) extend(v.key);
  for (const auto& v : grid.free()) extend(v.key);
  formats::Grid2D frame;
  frame.resolution = cell;
  frame.origin = lo.cast<double>() * grid.resolution();
  const Eigen::Vector2d size = (hi - lo + Eigen::Vector2i::Ones()).cast<double>() * grid.resolution();
  frame.width = std::max(1, static_cast<int>(std::ceil(size.x() / cell - kEps)));
  frame.height = std::max(1, static_cast<int>(std::ceil(size.y() / cell - kEps)));
  frame.cells.assign(static_cast<std::size_t>(frame.width) * frame.height, formats::Cell::kUnknown);
  return frame;
}

/// Voxel layers (key z) whose centres lie in [z_lo, z_hi]; the one layer holding the middle when
/// the band is thinner than a voxel.
std::pair<int, int> band_layers(double z_lo, double z_hi, double voxel) {
  const int first = static_cast<int>(std::ceil(z_lo / voxel - 0.5 - kEps));
  const int last = static_cast<int>(std::floor(z_hi / voxel - 0.5 + kEps));
  if (first <= last) return {first, last};
  const int middle = static_cast<int>(std::floor(0.5 * (z_lo + z_hi) / voxel));
  return {middle, middle};
}

float probability(float log_odds) { return 1.0f / (1.0f + std::exp(-log_odds)); }

/// Occupied if any band voxel is occupied, free if `min_free` were seen free,
/// unknown otherwise; probability = max belief over the observed voxels (0.5 where none).
/// `in_band(key)` says which voxels count; `points` (when given) gets the colored points of the
/// occupied band voxels per cell.
template <class InBand>
formats::Grid2D band_map(const FrozenGrid& grid, formats::Grid2D map, InBand&& in_band, std::size_t min_free,
                         std::size_t* band_voxels, std::vector<std::uint32_t>* points = nullptr) {
  const std::size_t n = map.cells.size();
  std::vector<std::uint8_t> occupied(n, 0);
  std::vector<std::size_t> free_count(n, 0);
  std::vector<float> max_log_odds(n, -std::numeric_limits<float>::infinity());
  if (points) points->assign(n, 0);
  std::size_t voxels = 0;
  for (const auto& v : grid.occupied()) {
    if (!in_band(v.key)) continue;
    ++voxels;
    for_each_cell(map, v.key, grid.resolution(), [&](std::size_t c) {
      occupied[c] = 1;
      max_log_odds[c] = std::max(max_log_odds[c], v.log_odds);
      if (points) (*points)[c] += v.texture.color_count;
    });
  }
  for (const auto& v : grid.free()) {
    if (!in_band(v.key)) continue;
    ++voxels;
    for_each_cell(map, v.key, grid.resolution(), [&](std::size_t c) {
      ++free_count[c];
      max_log_odds[c] = std::max(max_log_odds[c], v.log_odds);
    });
  }
  map.occupancy_probability.assign(n, 0.5f);
  for (std::size_t c = 0; c < n; ++c) {
    if (occupied[c]) map.cells[c] = formats::Cell::kOccupied;
    else if (free_count[c] >= std::max<std::size_t>(min_free, 1)) map.cells[c] = formats::Cell::kFree;
    if (std::isfinite(max_log_odds[c])) map.occupancy_probability[c] = probability(max_log_odds[c]);
  }
  if (band_voxels) *band_voxels = voxels;
  return map;
}

/// Topmost occupied voxel per cell with its centre at most `z_max` [m world].
TopView top_view(const FrozenGrid& grid, const formats::Grid2D& frame, double z_max) {
  const std::size_t n = frame.cells.size();
  TopView view;
  view.top_z.assign(n, std::numeric_limits<float>::quiet_NaN());
  view.color.assign(n, formats::Rgb{});
  view.has_color.assign(n, 0);
  for (const auto& v : grid.occupied()) {
    if (grid.center(v.key).z() > z_max) continue;
    const auto top = static_cast<float>((v.key.z + 1) * grid.resolution());
    const auto color = v.mean_color();
    for_each_cell(frame, v.key, grid.resolution(), [&](std::size_t c) {
      if (!std::isnan(view.top_z[c]) && view.top_z[c] >= top) return;
      view.top_z[c] = top;
      view.has_color[c] = color ? 1 : 0;
      if (color) view.color[c] = *color;
    });
  }
  return view;
}

/// The 2D clean-up steps of floor_refine.hpp, as the config says.
void refine(formats::Grid2D& map, const std::vector<std::uint32_t>& points, const FloorConfig& config, FloorStats& stats) {
  const auto cells = [&](double metres) { return static_cast<int>(std::floor(metres / map.resolution + kEps)); };
  const auto freed = thin_range_spill(map, points, config.spill_sigmas);
  stats.spill_cells = static_cast<std::size_t>(std::count(freed.begin(), freed.end(), std::uint8_t{1}));
  stats.closed_cells = close_occupied_gaps(map, cells(config.close_gap_m), freed);
  stats.filled_free_cells = fill_free_gaps(map, cells(config.fill_free_gap_m));
}

Status check_config(const FloorConfig& config, const FrozenGrid& grid) {
  const auto usage = [](std::string message) { return Status(Error{ErrorCode::kUsage, std::move(message)}); };
  if (!(config.z_max > config.z_min)) return usage(fmt::format("floor: --z-max ({}) must be above --z-min ({})", config.z_max, config.z_min));
  if (config.resolution && !(*config.resolution > 0.0)) return usage(fmt::format("floor: --resolution must be > 0, got {}", *config.resolution));
  if (config.floor_z && !std::isfinite(*config.floor_z)) return usage("floor: --floor-z must be a number or 'auto'");
  if (config.slice_z && !std::isfinite(*config.slice_z)) return usage("floor: --slice-z must be a number");
  if (grid.occupied().empty()) return StageFailed("floor: the grid has no occupied voxels");
  return {};
}

}  // namespace

Result<FloorMaps> make_floor_maps(const FrozenGrid& grid, const FloorConfig& config) {
  if (auto st = check_config(config, grid); !st) return st.error();
  FloorMaps maps;
  if (config.floor_z) {
    maps.floor_z = *config.floor_z;
  } else {
    auto plane = estimate_floor(grid, config.ransac);
    if (!plane) return plane.error();
    maps.floor_z = plane->z;
    maps.plane = *plane;
  }
  const formats::Grid2D frame = make_frame(grid, config.resolution.value_or(grid.resolution()));
  maps.band_min_z = maps.floor_z + config.z_min;
  maps.band_max_z = maps.floor_z + config.z_max;
  const auto layers = band_layers(maps.band_min_z, maps.band_max_z, grid.resolution());
  const LocalFloor local = estimate_local_floor(grid, maps.floor_z, config.local_floor);
  maps.stats.raised_floor_tiles = local.raised_tiles;
  const auto in_band = [&](const VoxelKey& k) {
    if (k.z < layers.first || k.z > layers.second) return false;
    return local.raised_tiles == 0 || grid.center(k).z() >= local.surface_at(k) + config.z_min - 1e-6;
  };
  std::vector<std::uint32_t> points;
  maps.occupancy = band_map(grid, frame, in_band, config.min_free_voxels, &maps.stats.band_voxels, &points);
  refine(maps.occupancy, points, config, maps.stats);
  if (config.slice_z) {
    maps.slice_world_z = maps.floor_z + *config.slice_z;
    const int layer = static_cast<int>(std::floor(maps.slice_world_z / grid.resolution()));
    maps.slice = band_map(grid, frame, [layer](const VoxelKey& k) { return k.z == layer; }, 1, nullptr);
  }
  maps.top = top_view(grid, frame, maps.floor_z + config.view_z_max);
  for (const auto cell : maps.occupancy.cells) {
    if (cell == formats::Cell::kOccupied) ++maps.stats.occupied_cells;
    else if (cell == formats::Cell::kFree) ++maps.stats.free_cells;
    else ++maps.stats.unknown_cells;
  }
  return maps;
}

}  // namespace texgrid::pipeline
