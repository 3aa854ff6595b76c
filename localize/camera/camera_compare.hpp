#pragma once
// Debug comparisons of the camera model (the seed paper's Fig. 7): camera image | render (missing
// texture yellow, missing occupancy green) | difference of the normalized images, side by side.
#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>

#include "formats/robot_log.hpp"
#include "formats/status.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "localize/core/localization_run.hpp"

namespace texgrid::localize {

/// Three panels of `panel` size each (nearest-neighbour scaling keeps the blocky render visible).
/// The difference panel is |normalized inpainted render - normalized camera| summed over the
/// channels, white = 6 standard deviations. camera_bgr: CV_8UC3 of any size.
cv::Mat comparison_triptych(const cv::Mat& camera_bgr, const render::VoxelView& view, const CameraScoreConfig& config,
                            cv::Size panel = {320, 240});

/// Writes dir/compare_NNN.png (NNN = step) for `count` evenly spaced updates of `result`, rendered
/// from the mean pose at that step against the camera frame of that time. Errors name the file.
Status write_camera_comparisons(const std::filesystem::path& dir, const CameraSensorModel& model,
                                const formats::RobotLog& log, const LocalizationResult& result, std::size_t count = 4);

}  // namespace texgrid::localize
