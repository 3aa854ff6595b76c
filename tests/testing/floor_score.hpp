#pragma once
// A floor map scored against a true floor plan (floor_mesh_lab_truth.hpp): occupied and free IoU.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/grid2d.hpp"
#include "testing/floor_mesh_lab_truth.hpp"

namespace texgrid::test {

struct FloorScore {
  double occupied_iou = 0.0, free_iou = 0.0;
  std::size_t occupied_missed = 0, occupied_extra = 0, free_missed = 0, free_extra = 0;
};

/// IoU of the map's occupied (free) cells with the truth's, where occupied cells the truth calls
/// solid but does not require count neither way; `diff` gets one gray level per kind of
/// disagreement (0 extra occupied, 64 missed occupied, 128 missed free, 192 extra free, 255 agree).
inline FloorScore score_floor(const formats::Grid2D& map, const FloorTruth& truth, std::vector<std::uint8_t>& diff) {
  FloorScore s;
  std::size_t occ_and = 0, occ_or = 0, free_and = 0, free_or = 0;
  diff.assign(map.cells.size(), 255);
  for (std::size_t c = 0; c < map.cells.size(); ++c) {
    const bool m_occ = map.cells[c] == formats::Cell::kOccupied, m_free = map.cells[c] == formats::Cell::kFree;
    const bool t_occ = truth.occupied[c] != 0, t_free = truth.free[c] != 0;
    const bool m_occ_scored = m_occ && (t_occ || !truth.solid[c]);
    occ_and += m_occ && t_occ, occ_or += m_occ_scored || t_occ;
    free_and += m_free && t_free, free_or += m_free || t_free;
    if (t_free && !m_free) ++s.free_missed, diff[c] = 128;
    if (m_free && !t_free) ++s.free_extra, diff[c] = 192;
    if (m_occ_scored && !t_occ) ++s.occupied_extra, diff[c] = 0;
    if (t_occ && !m_occ) ++s.occupied_missed, diff[c] = 64;
  }
  s.occupied_iou = occ_or ? double(occ_and) / occ_or : 0.0;
  s.free_iou = free_or ? double(free_and) / free_or : 0.0;
  return s;
}

}  // namespace texgrid::test
