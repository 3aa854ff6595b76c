// texgrid render MAPDIR --pose x,y,yaw | --camera-pose x,y,z,qw,qx,qy,qz [--camera camera.yaml]
// [--size WxH] [-o VIEW.png] [--compare IMAGE [--json]]: the textured voxel map as the robot's
// camera would see it (missing texture yellow, missing occupancy green); with --compare, camera
// image | render | difference side by side (Fig. 7 of the textured-occupancy-grid paper), and with
// --json the sensor model's score of that image at that pose on stdout.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "localize/eval/plots.hpp"

namespace texgrid::cli {
namespace {

struct RenderOptions {
  std::string mapdir, pose, camera_pose, camera, size, output, compare;
  bool json = false;
};

Result<formats::Pose2> parse_pose(const std::string& text) {
  formats::Pose2 p;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.yaw) || c1 != ',' || c2 != ',' || !in.eof())
    return Error{ErrorCode::kUsage, fmt::format("--pose: expected x,y,yaw (metres, radians), got '{}'", text)};
  return p;
}

/// x,y,z,qw,qx,qy,qz: the camera's optical frame (x right, y down, z forward) in the map.
Result<formats::Pose3> parse_camera_pose(const std::string& text) {
  const auto usage = [&](const char* why) {
    return Error{ErrorCode::kUsage,
                 fmt::format("--camera-pose: expected x,y,z,qw,qx,qy,qz (metres; a unit quaternion), got '{}' ({})", text, why)};
  };
  std::vector<double> v;
  std::istringstream in(text);
  for (std::string field; std::getline(in, field, ',');) {
    std::size_t used = 0;
    double value = NAN;
    try {
      value = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != field.size() || !std::isfinite(value)) return usage("not a number");
    v.push_back(value);
  }
  if (v.size() != 7 || text.back() == ',') return usage("seven numbers");
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > 0.01) return usage("the quaternion's norm is not 1");
  formats::Pose3 T = formats::Pose3::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

Result<std::pair<int, int>> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof() || w <= 0 || h <= 0 || w > 8192 || h > 8192)
    return Error{ErrorCode::kUsage, fmt::format("--size: expected WxH in pixels, got '{}'", text)};
  return std::pair{w, h};
}

/// Where the image goes: nowhere for an empty -o or /dev/null (only the score is wanted).
bool writes_image(const std::string& output) { return !output.empty() && output != "/dev/null"; }

int run_render(const RenderOptions& o) {
  if (o.pose.empty() == o.camera_pose.empty())
    return report(Error{ErrorCode::kUsage, "render: give one of --pose x,y,yaw or --camera-pose x,y,z,qw,qx,qy,qz"});
  if (o.json && o.compare.empty()) return report(Error{ErrorCode::kUsage, "render: --json scores a --compare IMAGE"});
  if (!writes_image(o.output) && !o.json)
    return report(Error{ErrorCode::kUsage, "render: -o VIEW.png is needed unless --json prints the score"});
  std::optional<formats::Pose2> pose;
  std::optional<formats::Pose3> camera_pose;
  if (!o.pose.empty()) {
    auto p = parse_pose(o.pose);
    if (!p) return report(p.error());
    pose = *p;
  } else {
    auto p = parse_camera_pose(o.camera_pose);
    if (!p) return report(p.error());
    camera_pose = *p;
  }
  auto inputs = map_dir_files(o.mapdir);
  inputs.insert(inputs.end(), {o.camera, o.compare});
  if (writes_image(o.output))
    if (auto st = refuse_overwriting_inputs(o.output, inputs); !st) return report(st);
  formats::CameraConfig camera;
  if (!o.camera.empty()) {
    auto c = formats::read_camera_config(o.camera);
    if (!c) return report(c.error());
    camera = *c;
  }
  if (!o.size.empty()) {
    const auto size = parse_size(o.size);
    if (!size) return report(size.error());
    camera = camera.resized(size->first, size->second);
  }
  cv::Mat image;
  if (!o.compare.empty()) {
    image = cv::imread(o.compare, cv::IMREAD_COLOR);
    if (image.empty()) return report(BadInput(fmt::format("{}: cannot read the image", o.compare)));
    // Calibrated intrinsics hold for the image size they were calibrated at.
    if (camera.has_intrinsics() && o.size.empty() && (image.cols != camera.width || image.rows != camera.height))
      return report(BadInput(fmt::format("{}: the image is {}x{} px, the camera's intrinsics ({}) are for {}x{}", o.compare,
                                         image.cols, image.rows, o.camera, camera.width, camera.height)));
  }
  auto scene = localize::load_voxel_scene(o.mapdir);
  if (!scene) return report(scene.error());
  localize::CameraModelConfig config;
  config.camera = camera;
  const localize::CameraSensorModel model(std::move(scene).value(), config);
  const formats::Pose3 T_map_camera = camera_pose ? *camera_pose : model.camera_pose(*pose, camera);
  const auto view = model.render_view(T_map_camera, render::Pinhole::from_camera(camera));
  if (writes_image(o.output)) {
    const cv::Mat out = image.empty() ? render::debug_image(view)
                                      : localize::comparison_triptych(image, view, config.score, {camera.width, camera.height});
    if (auto st = localize::write_png(o.output, out); !st) return report(st);
    spdlog::info("render: {}x{} px, {} textured, {} missing texture, {} missing occupancy -> {}", camera.width,
                 camera.height, view.textured, view.missing_texture, view.missing_occupancy, o.output);
  }
  if (o.json) {
    // The sensor model's score (section V-B) at its scoring size; one pose has no particle set to
    // take a temperature from, so log_weight uses the constant sigma^2.
    const auto pinhole = model.scoring_camera(camera);
    const auto small = model.render_view(T_map_camera, pinhole);
    localize::ParticleScore s = localize::classify(small, config.score);
    localize::score(s, small, localize::scoring_image(image, config.score), config.score);
    const double log_weight = localize::log_weight(s, config.score);
    nlohmann::json j = {{"l2", s.zero_weight ? nlohmann::json(nullptr) : nlohmann::json(s.l2_squared)},
                        {"log_weight", std::isfinite(log_weight) ? nlohmann::json(log_weight) : nlohmann::json(nullptr)},
                        {"missing_texture", s.missing_texture},
                        {"missing_occupancy", s.missing_occupancy},
                        {"zero_weight", s.zero_weight},
                        {"sigma2", config.score.sigma2},
                        {"gaps", localize::gap_scoring_name(config.score.gaps)},
                        {"scoring_size", {pinhole.width, pinhole.height}}};
    std::cout << j.dump() << std::endl;
  }
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("render", describe_command("render"));
  auto o = std::make_shared<RenderOptions>();
  sub->add_option("MAPDIR", o->mapdir, "Map folder written by `texgrid build`")->required();
  sub->add_option("--pose", o->pose, "Robot pose x,y,yaw [m, m, rad] (the camera mounted as camera.yaml says)");
  sub->add_option("--camera-pose", o->camera_pose,
                  "Camera pose x,y,z,qw,qx,qy,qz in the map (camera to map; optical axes x right, y down, z forward)");
  sub->add_option("--camera", o->camera,
                  "camera.yaml: width, height and hfov_deg or fx, fy, cx, cy (default: 320x240, 48 deg, 0.19 m high)");
  sub->add_option("--size", o->size, "Render size WxH [px] (default: the camera's)");
  sub->add_option("-o,--output", o->output, "Output PNG (may be left out or /dev/null with --json)");
  sub->add_option("--compare", o->compare, "Camera image: write camera | render | difference side by side");
  sub->add_flag("--json", o->json,
                "With --compare: print the sensor model's l2, log_weight, missing_texture, missing_occupancy as JSON");
  return {sub, [o, &global] {
            (void)global;
            return run_render(*o);
          }};
}

}  // namespace texgrid::cli
