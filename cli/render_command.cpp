// texgrid render MAPDIR --pose x,y,yaw [--camera camera.yaml] [--size WxH] -o VIEW.png [--compare IMAGE]:
// the textured voxel map as the robot's camera would see it (missing texture yellow, missing
// occupancy green); with --compare, camera image | render | difference side by side (Fig. 7 of
// the textured-occupancy-grid paper).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "cli/command.hpp"
#include "cli/output_guard.hpp"
#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "localize/core/plots.hpp"

namespace texgrid::cli {
namespace {

struct RenderOptions {
  std::string mapdir, pose, camera, size, output, compare;
};

Result<formats::Pose2> parse_pose(const std::string& text) {
  formats::Pose2 p;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.yaw) || c1 != ',' || c2 != ',' || !in.eof())
    return Error{ErrorCode::kUsage, fmt::format("--pose: expected x,y,yaw (metres, radians), got '{}'", text)};
  return p;
}

Result<std::pair<int, int>> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof() || w <= 0 || h <= 0 || w > 8192 || h > 8192)
    return Error{ErrorCode::kUsage, fmt::format("--size: expected WxH in pixels, got '{}'", text)};
  return std::pair{w, h};
}

int run_render(const RenderOptions& o) {
  const auto pose = parse_pose(o.pose);
  if (!pose) return report(pose.error());
  auto inputs = map_dir_files(o.mapdir);
  inputs.insert(inputs.end(), {o.camera, o.compare});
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
  }
  auto scene = localize::load_voxel_scene(o.mapdir);
  if (!scene) return report(scene.error());
  localize::CameraModelConfig config;
  config.camera = camera;
  const localize::CameraSensorModel model(std::move(scene).value(), config);
  const auto view = model.render_view(model.camera_pose(*pose, camera), render::Pinhole::from_camera(camera));
  const cv::Mat out = image.empty() ? render::debug_image(view)
                                    : localize::comparison_triptych(image, view, config.score, {camera.width, camera.height});
  if (auto st = localize::write_png(o.output, out); !st) return report(st);
  spdlog::info("render: {}x{} px, {} textured, {} missing texture, {} missing occupancy -> {}", camera.width,
               camera.height, view.textured, view.missing_texture, view.missing_occupancy, o.output);
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("render", "The textured map as the robot's camera sees it from a pose");
  auto o = std::make_shared<RenderOptions>();
  sub->add_option("MAPDIR", o->mapdir, "Map folder written by `texgrid build`")->required();
  sub->add_option("--pose", o->pose, "Robot pose x,y,yaw [m, m, rad]")->required();
  sub->add_option("--camera", o->camera, "camera.yaml (default: 320x240, 48 deg, 0.19 m high)");
  sub->add_option("--size", o->size, "Render size WxH [px] (default: the camera's)");
  sub->add_option("-o,--output", o->output, "Output PNG")->required();
  sub->add_option("--compare", o->compare, "Camera image: write camera | render | difference side by side");
  return {sub, [o, &global] {
            (void)global;
            return run_render(*o);
          }};
}

}  // namespace texgrid::cli
