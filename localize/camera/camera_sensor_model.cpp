#include "localize/camera/camera_sensor_model.hpp"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/surface_patch.hpp"

namespace texgrid::localize {

render::VoxelSceneInput scene_input(const pipeline::FrozenGrid& grid) {
  render::VoxelSceneInput in;
  in.resolution = grid.resolution();
  in.occupied.reserve(grid.occupied().size());
  for (std::size_t i = 0; i < grid.occupied().size(); ++i) {
    const auto& v = grid.occupied()[i];
    render::SceneVoxel s;
    s.key = {v.key.x, v.key.y, v.key.z};
    if (const auto c = v.mean_color()) s.rgb = {c->r, c->g, c->b}, s.has_color = true;
    s.face_mask = v.texture.face_mask;
    if (const auto patch = pipeline::surface_patch(grid, i)) {
      s.has_surface = true, s.surface_both_sides = patch->both_sides;
      for (int a = 0; a < 3; ++a) s.surface_point[a] = float(patch->point[a]), s.surface_normal[a] = float(patch->normal[a]);
    }
    in.occupied.push_back(s);
  }
  in.free.reserve(grid.free().size());
  for (const auto& f : grid.free()) in.free.push_back({f.key.x, f.key.y, f.key.z});
  return in;
}

Result<render::VoxelScene> load_voxel_scene(const std::filesystem::path& mapdir) {
  auto grid = pipeline::load_map(mapdir);
  if (!grid) return grid.error();
  auto scene = render::VoxelScene::build(scene_input(*grid));
  if (!scene) return BadInput(mapdir.string() + ": " + scene.error().message);
  return scene;
}

CameraSensorModel::CameraSensorModel(render::VoxelScene scene, CameraModelConfig config)
    : scene_(std::move(scene)), config_(std::move(config)) {}

formats::CameraConfig CameraSensorModel::camera_for(const Observation& z) const {
  if (config_.camera) return *config_.camera;
  if (z.log != nullptr && z.log->camera) return *z.log->camera;
  return {};
}

render::Pinhole CameraSensorModel::scoring_camera(const formats::CameraConfig& camera) const {
  const render::Pinhole full = config_.intrinsics.value_or(render::Pinhole::from_camera(camera));
  return full.scaled(config_.score.width, config_.score.height);
}

formats::Pose3 CameraSensorModel::camera_pose(const formats::Pose2& robot, const formats::CameraConfig& camera) const {
  return formats::to_pose3(robot) * camera.T_base_camera();
}

const formats::CameraFrame* CameraSensorModel::frame_for(const Observation& z) const {
  return nearest_camera_frame(z, config_.max_image_dt_s);
}

cv::Mat CameraSensorModel::camera_image(const Observation& z) const {
  const auto* frame = frame_for(z);
  if (frame == nullptr) return {};
  if (config_.images) return config_.images(*frame, z.log);
  const auto path = frame->file.is_absolute() || z.log == nullptr ? frame->file : z.log->dir / frame->file;
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) spdlog::warn("{}: cannot read the camera image; step skipped", path.string());
  return image;
}

cv::Mat CameraSensorModel::scoring_image_for(const Observation& z) const {
  std::lock_guard lock(cache_mutex_);
  const auto* frame = frame_for(z);
  if (frame == nullptr) return {};
  if (frame != cached_frame_) {
    const cv::Mat image = camera_image(z);
    cached_image_ = image.empty() ? cv::Mat() : scoring_image(image, config_.score);
    cached_frame_ = frame;
  }
  return cached_image_;
}

bool CameraSensorModel::accepts(const Observation& z) const { return !scoring_image_for(z).empty(); }

double CameraSensorModel::terms(const Observation& /*z*/) const {
  return double(config_.score.width) * double(config_.score.height) * 3.0;
}

render::VoxelView CameraSensorModel::render_view(const formats::Pose3& T_world_camera,
                                                 const render::Pinhole& camera) const {
  return render::render_voxels(scene_, camera, T_world_camera, config_.max_range_m);
}

CameraWeighing CameraSensorModel::weigh_camera_poses(const cv::Mat& camera_normalized, const render::Pinhole& camera,
                                                     std::span<const formats::Pose3> T_world_camera,
                                                     std::span<double> out) const {
  const std::size_t n = T_world_camera.size();
  CameraWeighing result;
  result.scores.resize(n);
  std::vector<render::VoxelView> views(n);
  // 1) Render every particle's view and count its missing pixels.
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    views[i] = render_view(T_world_camera[i], camera);
    result.scores[i] = classify(views[i], config_.score);
  });
  // 2) Missing texture: too many uninformative views delay resampling, all weights equal.
  if (delays_resampling(result.scores, config_.score)) {
    result.batch.skip_resampling = true;
    std::fill(out.begin(), out.end(), 0.0);
    return result;
  }
  // 3) Inpaint and score the rest; too much missing occupancy: probability zero.
  tbb::parallel_for(std::size_t{0}, n,
                    [&](std::size_t i) { score(result.scores[i], views[i], camera_normalized, config_.score); });
  // 4) The temperature of this update (a constant, or from the spread of l^2 over the set).
  result.sigma2 = update_sigma2(result.scores, config_.score);
  for (std::size_t i = 0; i < n; ++i) out[i] = log_weight(result.scores[i], result.sigma2);
  for (const auto& s : result.scores) result.batch.zero_weight += s.zero_weight ? 1 : 0;
  return result;
}

double CameraSensorModel::run_sigma2(const Observation& z, double set_sigma2) const {
  if (config_.score.temperature != Temperature::kRunEffectiveSampleSize) return set_sigma2;
  std::lock_guard lock(run_mutex_);
  if (z.log != run_log_ || z.t < run_last_t_) run_sigma2s_.clear();
  run_log_ = z.log, run_last_t_ = z.t;
  run_sigma2s_.push_back(set_sigma2);
  const std::size_t window = config_.score.temperature_window;
  const auto first = window > 0 && run_sigma2s_.size() > window ? run_sigma2s_.end() - long(window) : run_sigma2s_.begin();
  std::vector<double> sorted(first, run_sigma2s_.end());
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  return sorted[sorted.size() / 2];
}

CameraWeighing CameraSensorModel::weigh_all_scored(const Observation& z, std::span<const formats::Pose2> poses,
                                                  std::span<double> out) const {
  const cv::Mat camera_normalized = scoring_image_for(z);
  if (camera_normalized.empty()) {
    std::fill(out.begin(), out.end(), 0.0);
    CameraWeighing none;
    none.batch = BatchWeighing{true, 0};
    return none;
  }
  const auto camera = camera_for(z);
  std::vector<formats::Pose3> T(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) T[i] = camera_pose(poses[i], camera);
  CameraWeighing w = weigh_camera_poses(camera_normalized, scoring_camera(camera), T, out);
  if (!w.batch.skip_resampling && config_.score.temperature == Temperature::kRunEffectiveSampleSize) {
    w.sigma2 = run_sigma2(z, w.sigma2);  // the set's own sigma^2 -> the run's median
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = log_weight(w.scores[i], w.sigma2);
  }
  return w;
}

std::optional<BatchWeighing> CameraSensorModel::weigh_all(const Observation& z, std::span<const formats::Pose2> poses,
                                                          std::span<double> out) const {
  return weigh_all_scored(z, poses, out).batch;
}

void CameraSensorModel::log_likelihood(const Observation& z, std::span<const formats::Pose2> poses,
                                       std::span<double> out) const {
  const cv::Mat camera_normalized = scoring_image_for(z);
  const auto camera = camera_for(z);
  const render::Pinhole pinhole = scoring_camera(camera);
  if (camera_normalized.empty()) {
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  std::vector<ParticleScore> scores(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto view = render_view(camera_pose(poses[i], camera), pinhole);
    scores[i] = classify(view, config_.score);
    score(scores[i], view, camera_normalized, config_.score);
  }
  const double sigma2 = update_sigma2(scores, config_.score);  // over the poses given, as over a particle set
  for (std::size_t i = 0; i < poses.size(); ++i) out[i] = log_weight(scores[i], sigma2);
}

}  // namespace texgrid::localize
