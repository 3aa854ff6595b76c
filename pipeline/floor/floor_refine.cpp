// 2D clean-up steps of the navigation map; see floor_refine.hpp.
#include "pipeline/floor/floor_refine.hpp"

#include <array>
#include <cmath>

namespace texgrid::pipeline {
namespace {

using formats::Cell;

constexpr std::array<std::array<int, 2>, 4> kAxisSteps = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

/// Cell at (ix, iy), kUnknown outside the map.
Cell cell_or_unknown(const formats::Grid2D& map, int ix, int iy) {
  return map.in_bounds(ix, iy) ? map.at(ix, iy) : Cell::kUnknown;
}

/// Calls fill(first, last, step) for every run of at most `max_gap` cells strictly between two
/// cells of kind `end` along rows (step (1, 0)) and columns (step (0, 1)) whose cells all satisfy
/// `inside`. Runs are found on the map as it is; `fill` marks them elsewhere.
template <class Inside, class Fill>
void for_each_gap(const formats::Grid2D& map, Cell end, int max_gap, Inside&& inside, Fill&& fill) {
  for (const auto& [dx, dy] : {std::array<int, 2>{1, 0}, std::array<int, 2>{0, 1}}) {
    for (int iy = 0; iy < map.height; ++iy) {
      for (int ix = 0; ix < map.width; ++ix) {
        if (map.at(ix, iy) != end) continue;
        int n = 1;
        while (n <= max_gap + 1 && map.in_bounds(ix + n * dx, iy + n * dy) && inside(ix + n * dx, iy + n * dy)) ++n;
        if (n == 1 || n > max_gap + 1 || !map.in_bounds(ix + n * dx, iy + n * dy)) continue;
        if (map.at(ix + n * dx, iy + n * dy) != end) continue;
        for (int k = 1; k < n; ++k) fill(static_cast<std::size_t>(iy + k * dy) * map.width + (ix + k * dx));
      }
    }
  }
}

}  // namespace

std::vector<std::uint8_t> thin_range_spill(formats::Grid2D& map, const std::vector<std::uint32_t>& points,
                                           double sigmas) {
  std::vector<std::uint8_t> freed(map.cells.size(), 0);
  if (sigmas < 0.0 || points.size() != map.cells.size()) return freed;
  const auto points_at = [&](int ix, int iy) { return points[static_cast<std::size_t>(iy) * map.width + ix]; };
  for (int iy = 0; iy < map.height; ++iy) {
    for (int ix = 0; ix < map.width; ++ix) {
      if (map.at(ix, iy) != Cell::kOccupied) continue;
      for (const auto& [dx, dy] : kAxisSteps) {
        const int wx = ix + dx, wy = iy + dy;
        if (cell_or_unknown(map, ix - dx, iy - dy) != Cell::kFree || cell_or_unknown(map, wx, wy) != Cell::kOccupied ||
            cell_or_unknown(map, wx + dx, wy + dy) != Cell::kUnknown)
          continue;
        const double v = points_at(ix, iy), total = v + points_at(wx, wy);
        if (total > 0.0 && v <= 0.5 * total + 0.5 * sigmas * std::sqrt(total)) {
          freed[static_cast<std::size_t>(iy) * map.width + ix] = 1;
          break;
        }
      }
    }
  }
  for (std::size_t c = 0; c < freed.size(); ++c) {
    if (freed[c]) map.cells[c] = Cell::kFree;
  }
  return freed;
}

std::size_t close_occupied_gaps(formats::Grid2D& map, int max_gap, const std::vector<std::uint8_t>& keep_free) {
  if (max_gap <= 0) return 0;
  std::vector<std::uint8_t> fill(map.cells.size(), 0);
  const auto inside = [&](int ix, int iy) {
    const std::size_t c = static_cast<std::size_t>(iy) * map.width + ix;
    return map.cells[c] != Cell::kOccupied && (keep_free.empty() || !keep_free[c]);
  };
  for_each_gap(map, Cell::kOccupied, max_gap, inside, [&](std::size_t c) { fill[c] = 1; });
  std::size_t filled = 0;
  for (std::size_t c = 0; c < fill.size(); ++c) {
    if (fill[c]) map.cells[c] = Cell::kOccupied, ++filled;
  }
  return filled;
}

std::size_t fill_free_gaps(formats::Grid2D& map, int max_gap) {
  if (max_gap <= 0) return 0;
  std::vector<std::uint8_t> fill(map.cells.size(), 0);
  const auto inside = [&](int ix, int iy) { return map.at(ix, iy) == Cell::kUnknown; };
  for_each_gap(map, Cell::kFree, max_gap, inside, [&](std::size_t c) { fill[c] = 1; });
  std::size_t filled = 0;
  for (std::size_t c = 0; c < fill.size(); ++c) {
    if (fill[c]) map.cells[c] = Cell::kFree, ++filled;
  }
  return filled;
}

}  // namespace texgrid::pipeline
