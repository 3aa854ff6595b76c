#pragma once
// RGB-D frames -> colored scans: each valid depth pixel back-projected through the pinhole model
// into the camera's optical frame (x right, y down, z forward), with its pixel's color.
#include <cstddef>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "formats/rgbd_frames.hpp"
#include "formats/status.hpp"

namespace texgrid::pipeline {

struct RgbdIngestConfig {
  double depth_scale = 0.001;  ///< [m per raw depth unit] (0.001: millimetres)
  double min_depth_m = 0.1;    ///< [m] nearer depths are dropped
  double max_depth_m = 8.0;    ///< [m] farther depths are dropped
};

struct IngestedFrame {
  formats::ColorCloud cloud;                               ///< camera optical frame
  formats::Pose3 T_world_camera = formats::Pose3::Identity();  ///< identity when the frame has no pose
  bool pose_known = false;
  std::size_t invalid_pixels = 0;    ///< depth 0
  std::size_t out_of_range = 0;      ///< outside [min_depth_m, max_depth_m]
};

/// Errors (kBadInput) name the frame: bad config, depth/color sizes that differ, no valid depth at all.
Result<IngestedFrame> rgbd_to_cloud(const formats::RgbdFrame& frame, const formats::CameraIntrinsics& K,
                                    const RgbdIngestConfig& config);

}  // namespace texgrid::pipeline
