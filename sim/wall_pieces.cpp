#include "sim/wall_pieces.hpp"

#include <algorithm>

namespace texgrid::sim {

std::vector<WallPiece> wall_pieces(const Wall& wall) {
  const double length = (wall.to - wall.from).norm();
  std::vector<Opening> openings = wall.openings;
  std::sort(openings.begin(), openings.end(),
            [](const Opening& a, const Opening& b) { return a.offset_m < b.offset_m; });
  std::vector<WallPiece> pieces;
  double cursor = 0.0;
  for (const Opening& o : openings) {
    const double begin = std::clamp(std::max(o.offset_m, cursor), 0.0, length);
    const double end = std::clamp(o.offset_m + o.width_m, begin, length);
    if (end <= begin) continue;
    const double bottom = std::clamp(o.bottom_m, 0.0, wall.height_m);
    const double top = std::clamp(o.top_m, bottom, wall.height_m);
    if (begin > cursor) pieces.push_back({cursor, begin, 0.0, wall.height_m, false, wall.material});
    if (bottom > 0.0) pieces.push_back({begin, end, 0.0, bottom, false, wall.material});
    if (top < wall.height_m) pieces.push_back({begin, end, top, wall.height_m, false, wall.material});
    if (o.panel) pieces.push_back({begin, end, bottom, top, true, *o.panel});
    cursor = end;
  }
  if (cursor < length) pieces.push_back({cursor, length, 0.0, wall.height_m, false, wall.material});
  return pieces;
}

}  // namespace texgrid::sim
