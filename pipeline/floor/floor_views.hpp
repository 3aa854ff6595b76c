#pragma once
// Pictures of the floor maps for people (the map_server files and floor_height.png are data):
//   floor_height_view.png  topmost voxel height, colour-mapped from the floor up, with a colour bar in metres
//   floor_prob_view.png    occupancy probability in grey (black occupied, white free), unknown in blue, with its scale
#include <opencv2/core.hpp>

#include "formats/grid2d.hpp"
#include "pipeline/floor/floor_map.hpp"

namespace texgrid::pipeline {

/// Heights from `floor_z` (bottom of the scale) to the highest voxel top; no voxel: grey.
cv::Mat render_height_view(const formats::Grid2D& frame, const TopView& top, double floor_z);

/// `grid.occupancy_probability` (cells without it: their trinary state); unknown cells light blue.
cv::Mat render_probability_view(const formats::Grid2D& grid);

}  // namespace texgrid::pipeline
