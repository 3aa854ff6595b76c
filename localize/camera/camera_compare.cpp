#include "localize/camera/camera_compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <set>

#include "localize/eval/plots.hpp"

namespace texgrid::localize {

cv::Mat comparison_triptych(const cv::Mat& camera_bgr, const render::VoxelView& view, const CameraScoreConfig& config,
                            cv::Size panel) {
  CameraScoreConfig at_view = config;
  at_view.width = view.color.cols, at_view.height = view.color.rows;
  const cv::Mat camera_small = [&] {
    cv::Mat m;
    cv::resize(camera_bgr, m, view.color.size(), 0, 0, cv::INTER_AREA);
    return m;
  }();
  cv::Mat diff;
  cv::absdiff(normalize_channels(inpainted(view, at_view)), normalize_channels(camera_small), diff);
  cv::Mat channels[3];
  cv::split(diff, channels);
  cv::Mat sum = channels[0] + channels[1] + channels[2], diff8, diff_bgr;
  sum.convertTo(diff8, CV_8U, 255.0 / 6.0);
  cv::cvtColor(diff8, diff_bgr, cv::COLOR_GRAY2BGR);
  const cv::Mat panels_in[3] = {camera_small, render::debug_image(view), diff_bgr};
  cv::Mat out(panel.height, panel.width * 3, CV_8UC3);
  for (int k = 0; k < 3; ++k) {
    cv::resize(panels_in[k], out(cv::Rect(k * panel.width, 0, panel.width, panel.height)), panel, 0, 0,
               k == 0 ? cv::INTER_AREA : cv::INTER_NEAREST);
  }
  return out;
}

Status write_camera_comparisons(const std::filesystem::path& dir, const CameraSensorModel& model,
                                const formats::RobotLog& log, const LocalizationResult& result, std::size_t count) {
  if (result.steps.size() < 2 || count == 0) return {};
  std::set<std::size_t> steps;
  const std::size_t updates = result.steps.size() - 1;
  for (std::size_t k = 0; k < count; ++k) steps.insert(1 + (count == 1 ? 0 : k * (updates - 1) / (count - 1)));
  for (const std::size_t step : steps) {
    const auto& record = result.steps[step];
    const Observation z{record.t, nullptr, nullptr, &log};
    const cv::Mat image = model.camera_image(z);
    if (image.empty()) continue;
    const auto camera = model.camera_for(z);
    const auto view = model.render_view(model.camera_pose(record.mean, camera), model.scoring_camera(camera));
    const cv::Mat triptych = comparison_triptych(image, view, model.config().score);
    if (auto st = write_png(dir / fmt::format("compare_{:03d}.png", step), triptych); !st) return st;
  }
  return {};
}

}  // namespace texgrid::localize
