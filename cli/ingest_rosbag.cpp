// texgrid ingest rosbag BAG -o LOGDIR: a ROS bag as texgrid's robot log folder (design.md LOGDIR/).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "cli/bag_input.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

int run_ingest_rosbag(const IngestRosbagOptions& o, const GlobalOptions& global) {
  std::vector<fs::path> inputs;
  auto run = read_bag_run(o.bag, o.config, &inputs);
  if (!run) return report(run.error());
  const std::string written[] = {"log.clf", "images.csv", "camera.yaml", "groundtruth.tum", "images/*.png"};
  if (auto st = refuse_overwriting_inputs_in(o.out_dir, written, inputs); !st) return report(st);
  formats::RobotLog& log = run->log;
  if (!run->images.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(o.out_dir) / "images", ec);
    if (ec) return report(BadInput(fmt::format("{}/images: cannot create: {}", o.out_dir, ec.message())));
    ProgressBar bar(fmt::format("writing {} camera frames", run->images.size()), global.quiet);
    for (std::size_t i = 0; i < run->images.size(); ++i) {
      const auto& image = run->images[i];
      const fs::path file = fs::path("images") / fmt::format("{:06d}.png", i);
      if (auto st = formats::rosbag::write_bag_image(image, fs::path(o.out_dir) / file); !st) return report(st);
      log.images.push_back({image.t, file, image.robot_pose});
      bar.update(double(i + 1) / double(run->images.size()));
    }
    bar.finish();
  }
  if (!o.config.image_topic.empty() && !log.camera)
    spdlog::warn("{}: no CameraInfo for {}: no camera.yaml written (name one with --camera-info)", o.bag, o.config.image_topic);
  if (log.camera)
    spdlog::info("camera.yaml from {}: {} x {}, hfov {:.1f} deg, {:.3f} m up, pitch {:.1f} deg", run->camera_info_source,
                 log.camera->width, log.camera->height, log.camera->hfov_deg, log.camera->height_m, log.camera->pitch_deg);
  if (auto st = formats::write_robot_log(o.out_dir, log); !st) return report(st);
  spdlog::info("wrote {}: {} scans, {} odometry readings, {} camera frames{}", o.out_dir, log.scans.size(), log.odometry.size(),
               log.images.size(), log.groundtruth.empty() ? "" : fmt::format(", {} reference poses", log.groundtruth.size()));
  return 0;
}

}  // namespace texgrid::cli
