#pragma once
// A wall with openings cut into solid pieces (boxes) and panels (doors, glass panes).
#include <string>
#include <vector>

#include "sim/world.hpp"

namespace texgrid::sim {

struct WallPiece {
  double begin_m = 0.0, end_m = 0.0;   ///< along the wall from `from` [m]
  double bottom_m = 0.0, top_m = 0.0;  ///< height range [m]
  bool is_panel = false;               ///< a thin panel filling an opening
  std::string material;
};

/// Openings are taken in order of offset and clipped to the wall; overlapping openings merge.
std::vector<WallPiece> wall_pieces(const Wall& wall);

}  // namespace texgrid::sim
