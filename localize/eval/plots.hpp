#pragma once
// Pictures of a run over the floor map (OpenCV drawing): the map in gray, trajectories, particle
// clouds (as the seed paper's Fig. 1). Images are BGR cv::Mat; write_png writes atomically.
#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/status.hpp"
#include "formats/trajectory.hpp"

namespace texgrid::localize {

/// map_server's gray levels: free 254, occupied 0, unknown 205; north (max y) up. Each cell is
/// `scale` x `scale` pixels.
cv::Mat render_map(const formats::Grid2D& grid, int scale = 1);
/// A scale that makes the map's longer side at least `min_pixels`.
int plot_scale(const formats::Grid2D& grid, int min_pixels = 600);

struct PlotPath {
  std::string label;
  const formats::Trajectory* trajectory = nullptr;
  cv::Scalar color;  ///< BGR
};

cv::Mat plot_trajectories(const formats::Grid2D& grid, const std::vector<PlotPath>& paths);
/// Particles as dots (brighter = heavier), the truth as a green circle and the estimate (weighted
/// mean) as a blue one, each with its heading, where given.
cv::Mat plot_particles(const formats::Grid2D& grid, const std::vector<formats::Pose2>& poses,
                       const std::vector<double>& weights, const formats::Pose2* truth, const std::string& title,
                       const formats::Pose2* estimate = nullptr);

Status write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace texgrid::localize
