#include "localize/core/free_space.hpp"

#include <algorithm>
#include <stdexcept>

namespace texgrid::localize {
namespace {

/// Labels 4-connected components of free cells by flood fill; returns the label of each cell
/// (0 = not free) and the size of each label.
std::vector<int> label_free_components(const formats::Grid2D& g, std::vector<std::size_t>& sizes) {
  std::vector<int> label(g.cells.size(), 0);
  sizes.assign(1, 0);
  std::vector<int> stack;
  for (int start = 0; start < int(g.cells.size()); ++start) {
    if (g.cells[start] != formats::Cell::kFree || label[start] != 0) continue;
    const int id = int(sizes.size());
    sizes.push_back(0);
    stack.assign(1, start);
    label[start] = id;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      ++sizes[id];
      const int x = c % g.width, y = c / g.width;
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (!g.in_bounds(nx[k], ny[k])) continue;
        const int n = ny[k] * g.width + nx[k];
        if (g.cells[n] == formats::Cell::kFree && label[n] == 0) {
          label[n] = id;
          stack.push_back(n);
        }
      }
    }
  }
  return label;
}

}  // namespace

std::size_t count_free_cells(const formats::Grid2D& grid) {
  return std::size_t(std::count(grid.cells.begin(), grid.cells.end(), formats::Cell::kFree));
}

FreeSpace::FreeSpace(const formats::Grid2D& grid) : grid_(&grid) {
  std::vector<std::size_t> sizes;
  const auto label = label_free_components(grid, sizes);
  const auto largest = std::max_element(sizes.begin() + 1, sizes.end());
  if (sizes.size() < 2) throw std::invalid_argument("FreeSpace: the map has no free cell");
  const int id = int(largest - sizes.begin());
  reachable_.assign(grid.cells.size(), 0);
  min_x_ = grid.width, min_y_ = grid.height, max_x_ = -1, max_y_ = -1;
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] != id) continue;
    reachable_[i] = 1;
    const int x = int(i) % grid.width, y = int(i) / grid.width;
    min_x_ = std::min(min_x_, x), max_x_ = std::max(max_x_, x);
    min_y_ = std::min(min_y_, y), max_y_ = std::max(max_y_, y);
  }
  reachable_count_ = *largest;
}

bool FreeSpace::reachable(double x, double y) const {
  const auto c = grid_->world_to_cell({x, y});
  return grid_->in_bounds(c.x(), c.y()) && reachable_[std::size_t(c.y()) * grid_->width + c.x()] != 0;
}

formats::Pose2 FreeSpace::sample(std::mt19937_64& rng) const {
  const auto& g = *grid_;
  std::uniform_real_distribution<double> ux(g.origin.x() + g.resolution * min_x_, g.origin.x() + g.resolution * (max_x_ + 1));
  std::uniform_real_distribution<double> uy(g.origin.y() + g.resolution * min_y_, g.origin.y() + g.resolution * (max_y_ + 1));
  std::uniform_real_distribution<double> uyaw(-M_PI, M_PI);
  // The reachable cells are at least one cell of the box, so the expected number of tries is
  // box area / reachable area.
  for (;;) {
    const double x = ux(rng), y = uy(rng);
    if (reachable(x, y)) return {x, y, uyaw(rng)};
  }
}

}  // namespace texgrid::localize
