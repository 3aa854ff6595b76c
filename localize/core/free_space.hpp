#pragma once
// Where a robot can be: the free cells of the floor map reachable from each other (the largest
// 4-connected free component), and uniform pose sampling over them by rejection sampling.
#include <random>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/pose.hpp"

namespace texgrid::localize {

class FreeSpace {
 public:
  /// Throws std::invalid_argument if the grid has no free cell (a programmer error: callers check
  /// `count_free_cells` on user maps first).
  explicit FreeSpace(const formats::Grid2D& grid);

  /// A pose uniform over the reachable free cells (position) and (-pi, pi] (yaw): rejection
  /// sampling over the bounding box of the reachable cells.
  formats::Pose2 sample(std::mt19937_64& rng) const;
  bool reachable(double x, double y) const;
  std::size_t reachable_cells() const { return reachable_count_; }

 private:
  const formats::Grid2D* grid_;
  std::vector<std::uint8_t> reachable_;  ///< per cell, 1 = in the largest free component
  std::size_t reachable_count_ = 0;
  int min_x_ = 0, min_y_ = 0, max_x_ = 0, max_y_ = 0;  ///< bounding box of the reachable cells
};

std::size_t count_free_cells(const formats::Grid2D& grid);

}  // namespace texgrid::localize
