#include "experiments/camera_scene_variants.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "formats/voxel_key.hpp"
#include "render/camera.hpp"

namespace texgrid::bench {
namespace {

constexpr SceneVariant kVariants[] = {{0.0, 0.0, false, false, false}, {0.0, 0.0, false, false, true},
                                      {0.5, 1.0, false, false, true},  {0.5, 1.0, true, true, true},
                                      {0.5, 1.0, false, true, true},   {0.5, 1.0, true, false, true},
                                      {0.5, 1.0, false, false, true, true}};

std::uint64_t pack(const render::VoxelIndex3& k) { return formats::pack_voxel_key(k); }

}  // namespace

std::span<const SceneVariant> scene_variants() { return kVariants; }

render::VoxelScene build_scene(const pipeline::FrozenGrid& grid, const SceneVariant& variant) {
  auto in = localize::scene_input(grid);
  in.surface_depth_voxels = variant.single, in.double_layer_depth_voxels = variant.twofold;
  in.surface_steps = variant.steps, in.vertical_depths = variant.vertical, in.one_sided_faces = variant.one_sided;
  in.fitted_surfaces = variant.fitted;
  return render::VoxelScene::build(in).value();
}

std::string variant_name(const SceneVariant& variant) {
  if (variant.fitted) return "fitted";
  return fmt::format("d{:.1f}/{:.1f}{}{}{}", variant.single, variant.twofold, variant.steps ? "s" : "",
                     variant.vertical ? "v" : "", variant.one_sided ? "" : " 2-sided");
}

double l2_of(const cv::Mat& bgr_small, const cv::Mat& camera_normalized) {
  return localize::squared_l2(localize::normalize_channels(bgr_small), camera_normalized);
}

void MeshCameraModel::log_likelihood(const localize::Observation& z, std::span<const formats::Pose2> poses,
                                     std::span<double> out) const {
  const cv::Mat image = camera_image(z);
  const auto camera = *z.log->camera;
  const auto small = camera.resized(score_.width, score_.height);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const formats::Pose3 T = formats::to_pose3(poses[i]) * camera.T_base_camera();
    cv::Mat view;
    if (area_) {
      cv::resize(render::render_image(mesh_, lighting_, camera, T), view, cv::Size(score_.width, score_.height), 0, 0,
                 cv::INTER_AREA);
    } else {
      view = render::render_image(mesh_, lighting_, small, T);
    }
    out[i] = -l2_of(view, image) / (2.0 * score_.sigma2);
  }
}

std::optional<localize::BatchWeighing> MeshCameraModel::weigh_all(const localize::Observation& z,
                                                                  std::span<const formats::Pose2> poses,
                                                                  std::span<double> out) const {
  tbb::parallel_for(std::size_t{0}, poses.size(),
                    [&](std::size_t i) { log_likelihood(z, poses.subspan(i, 1), out.subspan(i, 1)); });
  return localize::BatchWeighing{};
}

cv::Mat MeshCameraModel::camera_image(const localize::Observation& z) const {
  const auto* frame = localize::nearest_camera_frame(z, 0.25);
  if (frame == nullptr || z.log == nullptr || !z.log->camera) return {};
  const std::size_t i = std::size_t(frame - z.log->images.data());
  return i < run_.images.size() ? localize::scoring_image(run_.images[i], score_) : cv::Mat();
}

HybridModel::HybridModel(const localize::CameraSensorModel& map, const render::TriangleScene& mesh,
                         const render::Lighting& lighting, const sim::RobotRun& run, Mode mode,
                         const render::VoxelSceneInput* voxels)
    : map_(map), mesh_(mesh), lighting_(lighting), run_(run), mode_(mode) {
  if (voxels == nullptr) return;
  res_ = voxels->resolution;
  for (const auto& v : voxels->occupied)
    if (v.has_color) colors_[pack(v.key)] = cv::Vec3b(v.rgb[2], v.rgb[1], v.rgb[0]);
}

std::optional<localize::BatchWeighing> HybridModel::weigh_all(const localize::Observation& z,
                                                              std::span<const formats::Pose2> poses,
                                                              std::span<double> out) const {
  const auto* frame = localize::nearest_camera_frame(z, 0.25);
  const auto& cfg = map_.config().score;
  const cv::Mat image = localize::scoring_image(run_.images[std::size_t(frame - z.log->images.data())], cfg);
  const auto camera = *z.log->camera;
  const auto pinhole = map_.scoring_camera(camera);
  std::vector<render::VoxelView> views(poses.size());
  std::vector<localize::ParticleScore> scores(poses.size());
  tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t i) {
    views[i] = map_.render_view(map_.camera_pose(poses[i], camera), pinhole);
    scores[i] = localize::classify(views[i], cfg);
  });
  if (localize::delays_resampling(scores, cfg)) {
    std::fill(out.begin(), out.end(), 0.0);
    return localize::BatchWeighing{true, 0};
  }
  const auto small = camera.resized(cfg.width, cfg.height);
  tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t i) {
    if (scores[i].zero_weight) return void(out[i] = -std::numeric_limits<double>::infinity());
    const formats::Pose3 T = map_.camera_pose(poses[i], camera);
    const cv::Mat mesh = render::render_image(mesh_, lighting_, small, T);
    const cv::Mat gaps = views[i].classes != std::uint8_t(render::PixelClass::kTextured);
    cv::Mat mixed = views[i].color.clone();
    if (mode_ == Mode::kMeshWithGaps)
      mixed = cv::countNonZero(gaps) > 0 ? localize::inpaint_navier_stokes(mesh, gaps, cfg.inpaint_radius_px) : mesh;
    else mesh.copyTo(mixed, gaps);
    if (mode_ == Mode::kMapColorsOnMesh) recolor(mixed, gaps, small, T);
    out[i] = -l2_of(mixed, image) / (2.0 * cfg.sigma2);
  });
  return localize::BatchWeighing{};
}

void HybridModel::recolor(cv::Mat& image, const cv::Mat& gaps, const formats::CameraConfig& small,
                          const formats::Pose3& T) const {
  const auto rays = render::camera_rays(small, T);
  const auto hits = mesh_.cast(rays, {.pass_transparent = true, .coherent = true});
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const auto& h = hits[std::size_t(r) * image.cols + c];
      if (gaps.at<std::uint8_t>(r, c) != 0 || !h.valid()) continue;
      const Eigen::Vector3d p = (h.position - 0.25f * float(res_) * h.normal).cast<double>();  // just behind the surface
      const render::VoxelIndex3 k0{int(std::floor(p.x() / res_)), int(std::floor(p.y() / res_)), int(std::floor(p.z() / res_))};
      double best = 1e9;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const render::VoxelIndex3 k{k0[0] + dx, k0[1] + dy, k0[2] + dz};
            const auto it = colors_.find(pack(k));
            if (it == colors_.end()) continue;
            const Eigen::Vector3d centre((k[0] + 0.5) * res_, (k[1] + 0.5) * res_, (k[2] + 0.5) * res_);
            const double d = (centre - p).squaredNorm();
            if (d < best) best = d, image.at<cv::Vec3b>(r, c) = it->second;
          }
    }
}

}  // namespace texgrid::bench
