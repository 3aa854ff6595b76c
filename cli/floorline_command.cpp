// texgrid floorline IMAGE [--camera camera.yaml] [--laser-log LOGDIR --index K] -o DIR: one image
// through the floor-boundary pseudo-laser, every stage written out for tuning (the paper's Figs. 1-8).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "formats/atomic_file.hpp"
#include "formats/camera_config.hpp"
#include "formats/robot_log.hpp"
#include "localize/floorline/floorline.hpp"
#include "localize/floorline/floorline_debug.hpp"

namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string image, camera, laser_log, out_dir;
  int index = -1;
  localize::FloorlineConfig config;
};

Status write_png(const fs::path& path, const cv::Mat& image) {
  return formats::write_path_atomic(path, [&](const fs::path& temp) -> Status {
    if (!cv::imwrite(temp.string(), image)) return BadInput(fmt::format("{}: cannot write the image", path.string()));
    return {};
  });
}

Status write_stages(const fs::path& dir, const localize::FloorlineResult& result, const cv::Mat& scan_plot) {
  const auto& im = result.images;
  const std::pair<const char*, const cv::Mat*> stages[] = {
      {"hue", &im.hue},         {"saturation", &im.saturation}, {"value", &im.value},
      {"subtracted", &im.subtracted}, {"edges", &im.edges},   {"opened", &im.opened},
      {"dilated", &im.dilated}, {"scan", &scan_plot}};
  for (const auto& [name, mat] : stages) {
    if (auto st = write_png(dir / fmt::format("{}.png", name), *mat); !st) return st;
  }
  return write_png(dir / "rays.png", localize::draw_rays(result));
}

nlohmann::json scan_json(const localize::FloorlineResult& result, const std::optional<localize::LaserAgreement>& agree) {
  nlohmann::json j;
  j["rays"] = result.rays.size();
  j["rays_hit"] = result.rays_hit;
  j["beyond_horizon_or_range"] = result.beyond_horizon;
  j["readings"] = nlohmann::json::array();
  for (const auto& r : result.scan) {
    j["readings"].push_back({{"range_m", r.range_m}, {"bearing_rad", r.bearing_rad},
                             {"sigma_range_m", r.sigma_range_m}, {"sigma_bearing_rad", r.sigma_bearing_rad},
                             {"cov_range_bearing", r.covariance(0, 1)}, {"pixel", {r.pixel.x, r.pixel.y}}});
  }
  if (agree) {
    j["laser"] = {{"compared_within_3m", agree->compared}, {"median_abs_error_m", agree->median_abs_error_m},
                  {"median_abs_relative_error", agree->median_abs_relative_error}};
  }
  return j;
}

// The laser scan K of LOGDIR, in the robot frame, and the log's camera when it has one.
// Appends the log's files to `inputs`.
Result<std::vector<Eigen::Vector2d>> read_laser(const Options& o, std::optional<formats::CameraConfig>& camera,
                                                std::vector<fs::path>& inputs) {
  auto log = formats::read_robot_log(o.laser_log);
  if (!log) return log.error();
  inputs.insert(inputs.end(), log->files.begin(), log->files.end());
  if (o.index < 0 || o.index >= static_cast<int>(log->scans.size()))
    return Error{ErrorCode::kUsage, fmt::format("--index {}: {} has {} laser scans", o.index, o.laser_log,
                                                log->scans.size())};
  if (!camera && log->camera) camera = log->camera;
  return localize::laser_points_in_robot_frame(log->scans[static_cast<std::size_t>(o.index)]);
}

int run(const Options& o) {
  std::optional<formats::CameraConfig> camera;
  if (!o.camera.empty()) {
    auto read = formats::read_camera_config(o.camera);
    if (!read) return report(read.error());
    camera = *read;
  }
  std::vector<Eigen::Vector2d> laser;
  std::vector<fs::path> inputs = {o.image, o.camera};
  if (!o.laser_log.empty()) {
    auto read = read_laser(o, camera, inputs);
    if (!read) return report(read.error());
    laser = std::move(read).value();
  }
  const cv::Mat bgr = cv::imread(o.image, cv::IMREAD_COLOR);
  if (bgr.empty()) return report(BadInput(fmt::format("{}: not a readable image", o.image)));
  if (!camera) spdlog::warn("no --camera: using the default camera.yaml values");
  const auto result = localize::extract_floorline(bgr, camera.value_or(formats::CameraConfig{}), o.config);
  std::optional<localize::LaserAgreement> agree;
  if (!o.laser_log.empty()) agree = localize::compare_with_laser(result.scan, laser);

  const std::string written[] = {"hue.png",    "saturation.png", "value.png", "subtracted.png", "edges.png",
                                 "opened.png", "dilated.png",    "scan.png",  "rays.png",       "scan.json"};
  if (auto st = refuse_overwriting_inputs_in(o.out_dir, written, inputs); !st) return report(st);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) return report(BadInput(fmt::format("{}: cannot create: {}", o.out_dir, ec.message())));
  const fs::path dir(o.out_dir);
  if (auto st = write_stages(dir, result, localize::draw_scan_top_down(result.scan, laser)); !st) return report(st);
  const std::string text = scan_json(result, agree).dump(2) + "\n";
  if (auto st = formats::write_file_atomic(dir / "scan.json", [&](std::ostream& os) -> Status {
        os << text;
        return {};
      });
      !st)
    return report(st);
  spdlog::info("{}: {} of {} rays hit a boundary, {} readings -> {}", o.image, result.rays_hit, result.rays.size(),
               result.scan.size(), o.out_dir);
  if (agree) spdlog::info("vs laser within 3 m: {} compared, median |error| {:.3f} m ({:.1f}%)", agree->compared,
                          agree->median_abs_error_m, 100.0 * agree->median_abs_relative_error);
  return 0;
}

}  // namespace

Command add_floorline_command(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* sub = app.add_subcommand("floorline", describe_command("floorline"));
  auto opts = std::make_shared<Options>();
  auto& c = opts->config;
  sub->add_option("IMAGE", opts->image, "Color image (.png .jpg)")->required()->check(CLI::ExistingFile);
  sub->add_option("--camera", opts->camera, "camera.yaml (default: the log's, else built-in defaults)")
      ->check(CLI::ExistingFile);
  auto* log = sub->add_option("--laser-log", opts->laser_log, "Robot log directory with the true laser scans")
                  ->check(CLI::ExistingPath);
  sub->add_option("--index", opts->index, "Laser scan index in --laser-log to draw beside the image's scan")
      ->needs(log);
  log->needs(sub->get_option("--index"));
  sub->add_option("-o,--output", opts->out_dir, "Output folder")->required();
  sub->add_option("--canny-low", c.canny_low, "Canny low threshold")->capture_default_str();
  sub->add_option("--canny-high", c.canny_high, "Canny high threshold")->capture_default_str();
  sub->add_option("--min-size", c.min_component_px, "Remove edge groups smaller than this [px]")->capture_default_str();
  sub->add_option("--dilate", c.dilate_radius_px, "Disk radius of the dilation [px]")->capture_default_str();
  sub->add_option("--rays", c.num_rays, "Rays cast from the bottom middle")->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--fan", c.ray_fan_deg, "Angular span of the rays [deg]")->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  sub->add_option("--max-range", c.max_range_m, "Drop readings farther than this [m]")->capture_default_str();
  return {sub, [opts] { return run(*opts); }};
}

}  // namespace texgrid::cli
