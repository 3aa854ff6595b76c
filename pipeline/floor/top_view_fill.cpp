#include "pipeline/floor/top_view_fill.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace texgrid::pipeline {

TopView fill_top_view_gaps(const TopView& top, const formats::Grid2D& occupancy, const TopFillConfig& config,
                           std::size_t* filled) {
  TopView out = top;
  const int w = occupancy.width, h = occupancy.height;
  const double same_surface = occupancy.resolution + 1e-6;  // [m] neighbours within one voxel of the lowest
  std::size_t count = 0;
  for (int pass = 0; pass < config.max_gap_cells; ++pass) {
    const TopView before = out;  // each pass reads the previous one: gaps close from their edges inwards
    std::size_t this_pass = 0;
    for (int iy = 0; iy < h; ++iy) {
      for (int ix = 0; ix < w; ++ix) {
        const std::size_t c = static_cast<std::size_t>(iy) * w + ix;
        const float own = before.top_z[c];
        const bool empty = std::isnan(own);
        if (!empty && pass > 0) continue;  // pits are one cell: the first pass
        if (empty && occupancy.cells[c] == formats::Cell::kOccupied) continue;
        int known = 0, higher = 0;
        float lowest = std::numeric_limits<float>::infinity(), lowest_higher = lowest;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = ix + dx, y = iy + dy;
            if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= w || y >= h) continue;
            const float z = before.top_z[static_cast<std::size_t>(y) * w + x];
            if (std::isnan(z)) continue;
            ++known;
            lowest = std::min(lowest, z);
            if (!empty && z > own + config.pit_depth_voxels * occupancy.resolution) ++higher, lowest_higher = std::min(lowest_higher, z);
          }
        }
        if (empty) {
          const int needed = occupancy.cells[c] == formats::Cell::kFree ? config.min_known_free : config.min_known_unknown;
          if (known < needed) continue;
        } else {
          // a pit: a surface (a table top) whose own voxel the beams missed, the floor below seen instead
          if (higher < config.min_higher_around_pit) continue;
          lowest = lowest_higher;
        }
        double r = 0, g = 0, b = 0;
        int colored = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = ix + dx, y = iy + dy;
            if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= w || y >= h) continue;
            const std::size_t n = static_cast<std::size_t>(y) * w + x;
            const float z = before.top_z[n];
            if (std::isnan(z) || z < lowest - same_surface || z > lowest + same_surface || !before.has_color[n]) continue;
            r += before.color[n].r, g += before.color[n].g, b += before.color[n].b;
            ++colored;
          }
        }
        out.top_z[c] = lowest;
        out.has_color[c] = colored > 0 ? 1 : 0;
        if (colored > 0)
          out.color[c] = {static_cast<std::uint8_t>(std::lround(r / colored)), static_cast<std::uint8_t>(std::lround(g / colored)),
                          static_cast<std::uint8_t>(std::lround(b / colored))};
        ++this_pass;
      }
    }
    count += this_pass;
    if (this_pass == 0) break;
  }
  if (filled) *filled = count;
  return out;
}

}  // namespace texgrid::pipeline
