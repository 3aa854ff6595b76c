// The camera score's landscape around the true poses of the simulated lab (issue 8): for every
// robot frame, l^2 over a grid of XY offsets (yaw true) and over yaw offsets (XY true); where the
// minimum lies tells whether the model is biased and by what. Variants side by side:
//   model      the sensor model as the filter uses it (CameraSensorModel::weigh_camera_poses; a
//              lone pose over t1 missing texture is a delayed set and scores 1e9)
//   point      the voxel render at scoring size, one ray per pixel centre (no area average)
//   mesh-point the world's own mesh, shaded as the simulator does, one ray per pixel centre
//   mesh-area  the world's mesh at camera size, area-averaged like the camera image
// Run by hand: build-*/bench/camera_landscape_bench [--frames N] [--first K] [--step DEG] [--stations N]
//   TEXGRID_LANDSCAPE_TRACK=SEEDS: run the filter (50 particles) per scene variant instead
//   (TEXGRID_LANDSCAPE_ONLY=K: variant K only); TEXGRID_LANDSCAPE_DEPTH=1: surface offsets too;
//   TEXGRID_LANDSCAPE_MESH=1: the two mesh variants (with TRACK: the filter on the world's mesh
//   rendered instead of the map, =point or =area for one of them, ONLY=9 to skip the map variants;
//   TEXGRID_LANDSCAPE_CLASSES=1: per variant, the missing pixels at the true poses;
//   TEXGRID_LANDSCAPE_SKIRTS=1: concave edges closed (VoxelSceneInput::concave_skirts, off by default);
//   TEXGRID_LANDSCAPE_FIRST_SEED=K: filter seeds K.. (default 1); TEXGRID_LANDSCAPE_WORLD_SEED=K: the
//   simulated map, odometry and images drawn with seed K (default 1); TEXGRID_LANDSCAPE_HYBRID=1: per map variant also the mesh with the map's gaps inpainted, and
//   the map's textured pixels with the mesh's in its gaps, and the map's colors on the mesh's
//   geometry (=gaps, =map, =colors for one of them)); TEXGRID_LANDSCAPE_DUMP=DIR: per-frame images
//   (camera | mesh | render | inpainted, 64x48 x5); TEXGRID_LANDSCAPE_VERBOSE=1: per-frame minima.
// Then the scene variants d<lone depth>/<two-layer depth>[s: patchworks][v: vertical faces too].
#include <fmt/format.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <map>
#include <unordered_map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "render/camera.hpp"
#include "tests/camera_sim.hpp"

namespace {

using namespace texgrid;

constexpr double kReach = 0.30, kXyStep = 0.05;   ///< [m] XY offsets on a grid of +-kReach
constexpr int kYawSteps = 8;                      ///< yaw offsets of +-kYawSteps degrees

struct Landscape {
  double dist_sum = 0, fwd_sum = 0, lat_sum = 0, yaw_abs_sum = 0, yaw_sum = 0, at_truth_excess = 0;
  int frames = 0, far = 0;
};

using ScoreFn = std::function<double(const formats::Pose2&)>;

void add_frame(Landscape& acc, const formats::Pose2& truth, const ScoreFn& l2) {
  const int n = int(std::lround(kReach / kXyStep));
  double best = std::numeric_limits<double>::infinity(), bx = 0, by = 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const formats::Pose2 p = formats::compose(truth, {i * kXyStep, j * kXyStep, 0.0});
      const double v = l2(p);
      if (v < best) best = v, bx = i * kXyStep, by = j * kXyStep;
    }
  double best_yaw = std::numeric_limits<double>::infinity(), yaw = 0;
  for (int k = -kYawSteps; k <= kYawSteps; ++k) {
    const double v = l2(formats::compose(truth, {0.0, 0.0, k * M_PI / 180.0}));
    if (v < best_yaw) best_yaw = v, yaw = k;
  }
  const double d = std::hypot(bx, by);
  acc.dist_sum += d, acc.fwd_sum += bx, acc.lat_sum += by, acc.yaw_abs_sum += std::abs(yaw), acc.yaw_sum += yaw;
  acc.at_truth_excess += l2(truth) - best;
  acc.far += d > 0.1 ? 1 : 0;
  if (std::getenv("TEXGRID_LANDSCAPE_VERBOSE"))
    fmt::print("  frame {:2}: argmin fwd {:+.2f} left {:+.2f} yaw {:+.0f}; l2 truth {:.0f} min {:.0f}\n", acc.frames, bx, by,
               yaw, l2(truth), best);
  ++acc.frames;
}

/// Per surface class (floor, ceiling, vertical): how far the voxel render's hit lies in front of
/// the world mesh's along the mesh surface's normal [m], where both hits lie within 0.5 m along the ray.
struct DepthError {
  double sum = 0, abs_sum = 0;
  std::size_t n = 0;
};

void depth_errors(const render::TriangleScene& mesh, const std::vector<render::VoxelScene>& scenes,
                  const render::Pinhole& cam, const formats::Pose3& T, std::vector<std::array<DepthError, 3>>& acc) {
  std::vector<render::Ray> rays;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  for (int r = 0; r < cam.height; ++r)
    for (int c = 0; c < cam.width; ++c) {
      const Eigen::Vector3f d((float)((c + 0.5 - cam.cx) / cam.fx), (float)((r + 0.5 - cam.cy) / cam.fy), 1.0f);
      rays.push_back({T.translation().cast<float>(), (R * d).normalized(), 0.0f, 30.0f});
    }
  const auto truth = mesh.cast(rays, {.pass_transparent = true, .coherent = true});
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const auto hits = scenes[k].triangles().cast(rays, {.pass_transparent = false, .coherent = true});
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!truth[i].valid() || !hits[i].valid() || hits[i].material == 1) continue;
      const double along = double(truth[i].distance) - double(hits[i].distance);
      if (std::abs(along) > 0.5) continue;
      const double e = along * std::abs(double(truth[i].normal.dot(rays[i].direction)));
      const int cls = truth[i].normal.z() > 0.9f ? 0 : truth[i].normal.z() < -0.9f ? 1 : 2;
      acc[k][cls].sum += e, acc[k][cls].abs_sum += std::abs(e), ++acc[k][cls].n;
    }
  }
}

double l2_of(const cv::Mat& bgr_small, const cv::Mat& camera_normalized) {
  return localize::squared_l2(localize::normalize_channels(bgr_small), camera_normalized);
}

/// l^2 over the rendered (textured) pixels only, both images normalized over those pixels, scaled
/// to the whole image: what the score would be if unrendered pixels neither counted nor shifted the
/// normalization (the paper inpaints them instead).
double masked_l2(const render::VoxelView& view, const cv::Mat& camera_small) {
  const cv::Mat mask = view.classes == std::uint8_t(render::PixelClass::kTextured);
  const int n = cv::countNonZero(mask);
  if (std::size_t(n) < mask.total() / 2) return 1e9;
  cv::Mat a, b;
  view.color.convertTo(a, CV_32FC3), camera_small.convertTo(b, CV_32FC3);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(a, ma, sa, mask), cv::meanStdDev(b, mb, sb, mask);
  double sum = 0;
  for (int r = 0; r < a.rows; ++r)
    for (int c = 0; c < a.cols; ++c) {
      if (!mask.at<std::uint8_t>(r, c)) continue;
      for (int k = 0; k < 3; ++k) {
        const double x = (a.at<cv::Vec3f>(r, c)[k] - ma[k]) / std::max(sa[k], 1e-6);
        const double y = (b.at<cv::Vec3f>(r, c)[k] - mb[k]) / std::max(sb[k], 1e-6);
        sum += (x - y) * (x - y);
      }
    }
  return sum * double(mask.total()) / n;
}

/// The camera sensor model's score with the world's own mesh rendered instead of the voxel map
/// (a perfect map): tells whether tracking is limited by the map or by the filter. Shaded as the
/// simulator does; `area`: rendered at camera size and area-averaged like the camera image, else
/// one ray per scoring pixel. No pixel is missing, so resampling is never delayed.
class MeshCameraModel final : public localize::SensorModel {
 public:
  MeshCameraModel(const render::TriangleScene& mesh, const render::Lighting& lighting, const sim::RobotRun& run,
                  localize::CameraScoreConfig score, bool area)
      : mesh_(mesh), lighting_(lighting), run_(run), score_(score), area_(area) {}
  void log_likelihood(const localize::Observation& z, std::span<const formats::Pose2> poses,
                      std::span<double> out) const override {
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
  bool accepts(const localize::Observation& z) const override { return !camera_image(z).empty(); }
  double terms(const localize::Observation&) const override { return double(score_.width * score_.height * 3); }
  std::optional<localize::BatchWeighing> weigh_all(const localize::Observation& z, std::span<const formats::Pose2> poses,
                                                   std::span<double> out) const override {
    tbb::parallel_for(std::size_t{0}, poses.size(),
                      [&](std::size_t i) { log_likelihood(z, poses.subspan(i, 1), out.subspan(i, 1)); });
    return localize::BatchWeighing{};
  }

 private:
  cv::Mat camera_image(const localize::Observation& z) const {  // normalized, scoring size
    const auto* frame = localize::nearest_camera_frame(z, 0.25);
    if (frame == nullptr || z.log == nullptr || !z.log->camera) return {};
    const std::size_t i = std::size_t(frame - z.log->images.data());
    return i < run_.images.size() ? localize::scoring_image(run_.images[i], score_) : cv::Mat();
  }
  const render::TriangleScene& mesh_;
  const render::Lighting& lighting_;
  const sim::RobotRun& run_;
  localize::CameraScoreConfig score_;
  bool area_;
};

/// The voxel map's model with one part swapped for the world's mesh (which part of the map limits
/// tracking): the map's pixel classes decide delays and zero weights as in the model, then
/// `holes`: the mesh's render with the map's untextured pixels inpainted (the map's gaps only);
/// else: the map's colors where textured, the mesh's elsewhere (the map's textured pixels only).
class HybridModel final : public localize::SensorModel {
 public:
  enum class Mode { kMeshWithGaps, kMapWithMeshInGaps, kMapColorsOnMesh };
  HybridModel(const localize::CameraSensorModel& map, const render::TriangleScene& mesh, const render::Lighting& lighting,
              const sim::RobotRun& run, Mode mode, const render::VoxelSceneInput* voxels = nullptr)
      : map_(map), mesh_(mesh), lighting_(lighting), run_(run), mode_(mode) {
    if (voxels == nullptr) return;
    res_ = voxels->resolution;
    for (const auto& v : voxels->occupied)
      if (v.has_color) colors_[pack(v.key)] = cv::Vec3b(v.rgb[2], v.rgb[1], v.rgb[0]);
  }
  void log_likelihood(const localize::Observation&, std::span<const formats::Pose2>, std::span<double>) const override {}
  bool accepts(const localize::Observation& z) const override { return map_.accepts(z); }
  double terms(const localize::Observation& z) const override { return map_.terms(z); }
  std::optional<localize::BatchWeighing> weigh_all(const localize::Observation& z, std::span<const formats::Pose2> poses,
                                                   std::span<double> out) const override {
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
    tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t i) {
      if (scores[i].zero_weight) return void(out[i] = -std::numeric_limits<double>::infinity());
      const cv::Mat mesh = render::render_image(mesh_, lighting_, camera.resized(cfg.width, cfg.height),
                                                map_.camera_pose(poses[i], camera));
      const cv::Mat gaps = views[i].classes != std::uint8_t(render::PixelClass::kTextured);
      cv::Mat mixed = views[i].color.clone();
      if (mode_ == Mode::kMeshWithGaps)
        mixed = cv::countNonZero(gaps) > 0 ? localize::inpaint_navier_stokes(mesh, gaps, cfg.inpaint_radius_px) : mesh;
      else mesh.copyTo(mixed, gaps);
      if (mode_ == Mode::kMapColorsOnMesh) recolor(mixed, gaps, camera.resized(cfg.width, cfg.height), map_.camera_pose(poses[i], camera));
      out[i] = -l2_of(mixed, image) / (2.0 * cfg.sigma2);
    });
    return localize::BatchWeighing{};
  }

 private:
  const localize::CameraSensorModel& map_;
  const render::TriangleScene& mesh_;
  const render::Lighting& lighting_;
  static std::int64_t pack(const render::VoxelIndex3& k) {
    return (std::int64_t(k[0] + (1 << 20)) << 42) | (std::int64_t(k[1] + (1 << 20)) << 21) | std::int64_t(k[2] + (1 << 20));
  }
  /// Textured pixels take the color of the map voxel at the mesh's hit (true geometry, map colors).
  void recolor(cv::Mat& image, const cv::Mat& gaps, const formats::CameraConfig& small, const formats::Pose3& T) const {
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
  const sim::RobotRun& run_;
  Mode mode_;
  double res_ = 0.05;
  std::unordered_map<std::int64_t, cv::Vec3b> colors_;
};

/// Mean / max XY error of the best lineage (and of the weighted mean) over `seeds` runs, 50 particles.
void track(const test::CameraSimWorld& w, const localize::SensorModel& m, int seeds, const std::string& name) {
  double mean = 0, max = 0, delayed = 0, wmean = 0, wmax = 0;
  const char* first_env = std::getenv("TEXGRID_LANDSCAPE_FIRST_SEED");  // validation seeds: not the tuned ones
  const int first = first_env != nullptr ? std::atoi(first_env) : 1;
  for (int seed = first; seed < first + seeds; ++seed) {
    const auto r = test::run_filter(w, m, test::fixed_filter(50), std::uint64_t(seed));
    const auto e = test::errors(r.best, w.run.log.groundtruth);
    const auto em = test::errors(r.mean, w.run.log.groundtruth);
    if (!e || !em) continue;
    mean += e->mean_xy / seeds, max = std::max(max, e->max_xy);
    wmean += em->mean_xy / seeds, wmax = std::max(wmax, em->max_xy);
    if (std::getenv("TEXGRID_LANDSCAPE_VERBOSE")) {  // where along the run the error grows
      fmt::print("  seed {} mean {:.3f} max {:.3f}; error per update [cm]:", seed, e->mean_xy, e->max_xy);
      for (std::size_t i = 0; i < r.best.size(); ++i) {
        const auto t = localize::pose_at(w.run.log.groundtruth, r.best[i].t, 0.05);
        if (t) fmt::print(" {:.0f}", 100 * std::hypot(r.best[i].pose.translation().x() - t->x, r.best[i].pose.translation().y() - t->y));
      }
      fmt::print("\n");
    }
    for (std::size_t i = 1; i < r.steps.size(); ++i) delayed += r.steps[i].stats.resampling_delayed ? 1.0 / seeds : 0.0;
  }
  fmt::print("track {:>11}: {} seeds, 50 particles, camera vs truth: mean {:.3f} m, max {:.3f} m (weighted mean: {:.3f} / "
             "{:.3f} m), {:.1f} of {} updates delayed\n",
             name, seeds, mean, max, wmean, wmax, delayed, w.run.log.scans.size() - 1);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 40;
  double step = 0.6;
  std::size_t stations = 0;  // 0: all of the lab's 9
  std::size_t first = 0;     // frames before this one are not scored
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--frames") == 0) frames = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--step") == 0) step = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--stations") == 0) stations = std::size_t(std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--first") == 0) first = std::size_t(std::atoi(argv[i + 1]));
  }
  const std::string world_file = std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml";
  const char* world_seed = std::getenv("TEXGRID_LANDSCAPE_WORLD_SEED");  // scans, odometry and images of another draw
  auto w = test::simulate_camera_world(world_file, {.angular_step_deg = step, .max_stations = stations, .max_frames = frames,
                                                    .seed = world_seed != nullptr ? std::uint64_t(std::atoll(world_seed)) : 1});
  if (!w) return fmt::print(stderr, "{}\n", w.error().message), 1;
  if (std::getenv("TEXGRID_LANDSCAPE_DEPTH")) {  // the floor's and ceiling's voxel layers
    std::map<int, std::size_t> layers;
    for (const auto& v : w->grid.occupied())
      if (v.key.z <= 1 || v.key.z >= 48) ++layers[v.key.z];
    for (const auto& [z, n] : layers) fmt::print("occupied voxels in layer z = {}: {}\n", z, n);
  }
  auto world = sim::load_world(world_file);
  auto mesh = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  const localize::CameraSensorModel model(render::VoxelScene::build(localize::scene_input(w->grid)).value(),
                                          test::in_memory_images(w->run));
  struct Depths {
    double single, twofold;
    bool steps, vertical, one_sided;
  };
  // Before the landscape study; one-sided faces only; the default (floor, ceiling and tops drawn
  // inside their voxels); the simulated lab's best (patchworks and vertical faces too: worse on
  // the 4-station map of camera_sim_test); vertical depths only; patchworks only.
  const Depths depths[] = {{0.0, 0.0, false, false, false}, {0.0, 0.0, false, false, true}, {0.5, 1.0, false, false, true},
                           {0.5, 1.0, true, true, true},     {0.5, 1.0, false, true, true},  {0.5, 1.0, true, false, true}};
  const auto scene_of = [&](const Depths& d) {
    auto in = localize::scene_input(w->grid);
    in.surface_depth_voxels = d.single, in.double_layer_depth_voxels = d.twofold;
    in.surface_steps = d.steps, in.vertical_depths = d.vertical, in.one_sided_faces = d.one_sided;
    in.concave_skirts = std::getenv("TEXGRID_LANDSCAPE_SKIRTS") != nullptr;
    return render::VoxelScene::build(in).value();
  };
  const auto name_of = [](const Depths& d) {
    return fmt::format("d{:.1f}/{:.1f}{}{}{}", d.single, d.twofold, d.steps ? "s" : "", d.vertical ? "v" : "",
                       d.one_sided ? "" : " 2-sided");
  };
  if (std::getenv("TEXGRID_LANDSCAPE_CLASSES")) {  // per variant: missing pixels at the true poses
    const auto camera = *w->run.log.camera;
    const auto pinhole = model.scoring_camera(camera);
    for (const Depths& d : depths) {
      const auto scene = scene_of(d);
      double texture = 0, occupancy = 0;
      int frames_n = 0, over_t1 = 0;
      for (const auto& image : w->run.log.images) {
        const auto truth = localize::pose_at(w->run.log.groundtruth, image.t, 0.05);
        if (!truth) continue;
        const auto s = localize::classify(render::render_voxels(scene, pinhole, model.camera_pose(*truth, camera), 30.0f),
                                          model.config().score);
        texture += s.missing_texture, occupancy += s.missing_occupancy, ++frames_n;
        over_t1 += s.missing_texture > model.config().score.missing_texture_t1 ? 1 : 0;
      }
      fmt::print("{:>11}: {} skirts; at {} true poses: missing texture {:.2f}%, missing occupancy {:.2f}%, {} over t1\n",
                 name_of(d), scene.stats().skirts, frames_n, 100 * texture / frames_n, 100 * occupancy / frames_n, over_t1);
    }
    return 0;
  }
  if (const char* seeds_env = std::getenv("TEXGRID_LANDSCAPE_TRACK")) {  // the filter itself, 50 particles
    const int seeds = std::atoi(seeds_env);
    const char* only = std::getenv("TEXGRID_LANDSCAPE_ONLY");  // one variant: its index
    localize::CameraModelConfig config;
    if (const char* s2 = std::getenv("TEXGRID_LANDSCAPE_SIGMA2")) config.score.sigma2 = std::atof(s2);
    if (const char* mesh_env = std::getenv("TEXGRID_LANDSCAPE_MESH")) {  // the world's mesh instead of the map
      const std::string which = mesh_env;
      if (which != "area") track(*w, MeshCameraModel(*mesh, world->lighting, w->run, config.score, false), seeds, "mesh-point");
      if (which != "point") track(*w, MeshCameraModel(*mesh, world->lighting, w->run, config.score, true), seeds, "mesh-area");
    }
    for (std::size_t k = 0; k < std::size(depths); ++k) {
      if (only != nullptr && std::size_t(std::atoi(only)) != k) continue;
      const localize::CameraSensorModel m(scene_of(depths[k]), test::in_memory_images(w->run, config));
      track(*w, m, seeds, name_of(depths[k]));
      if (std::getenv("TEXGRID_LANDSCAPE_HYBRID")) {  // which part of the map limits tracking
        const std::string which = std::getenv("TEXGRID_LANDSCAPE_HYBRID");
        const auto in = localize::scene_input(w->grid);
        using Mode = HybridModel::Mode;
        if (which == "1" || which == "gaps") track(*w, HybridModel(m, *mesh, world->lighting, w->run, Mode::kMeshWithGaps), seeds, "mesh+gaps");
        if (which == "1" || which == "map") track(*w, HybridModel(m, *mesh, world->lighting, w->run, Mode::kMapWithMeshInGaps), seeds, "map+mesh");
        if (which == "1" || which == "colors")
          track(*w, HybridModel(m, *mesh, world->lighting, w->run, Mode::kMapColorsOnMesh, &in), seeds, "mapcol@mesh");
      }
    }
    return 0;
  }
  const auto& log = w->run.log;
  const auto camera = *log.camera;
  const auto cfg = model.config().score;
  const auto pinhole = model.scoring_camera(camera);
  const bool with_mesh = std::getenv("TEXGRID_LANDSCAPE_MESH") != nullptr;
  std::vector<render::VoxelScene> scenes;
  std::vector<std::string> names = {"model", "point", "mesh-point", "mesh-area", "masked"};
  for (const Depths& d : depths) {
    scenes.push_back(scene_of(d));
    names.push_back(name_of(d));
  }
  const std::size_t first_scene = names.size() - scenes.size();
  std::vector<Landscape> acc(names.size());
  std::vector<std::array<DepthError, 3>> depth_acc(scenes.size());
  for (std::size_t f = first; f < log.images.size(); ++f) {
    const auto truth = localize::pose_at(log.groundtruth, log.images[f].t, 0.05);
    if (!truth) continue;
    const cv::Mat z = localize::scoring_image(w->run.images[f], cfg);
    if (const char* dir = std::getenv("TEXGRID_LANDSCAPE_DUMP")) {
      cv::Mat cam_small, mesh_small;
      cv::resize(w->run.images[f], cam_small, cv::Size(cfg.width, cfg.height), 0, 0, cv::INTER_AREA);
      mesh_small = render::render_image(*mesh, world->lighting, camera.resized(cfg.width, cfg.height),
                                        model.camera_pose(*truth, camera));
      const auto view = model.render_view(model.camera_pose(*truth, camera), pinhole);
      cv::Mat row, big;
      cv::hconcat(std::vector<cv::Mat>{cam_small, mesh_small, render::debug_image(view), localize::inpainted(view, cfg)}, row);
      cv::resize(row, big, row.size() * 5, 0, 0, cv::INTER_NEAREST);
      cv::imwrite(fmt::format("{}/frame_{:02d}.png", dir, f), big);
    }
    if (std::getenv("TEXGRID_LANDSCAPE_DEPTH")) depth_errors(*mesh, scenes, pinhole, model.camera_pose(*truth, camera), depth_acc);
    const ScoreFn fns[4] = {
        [&](const formats::Pose2& p) {
          const formats::Pose3 T = model.camera_pose(p, camera);
          double out = 0;
          const auto r = model.weigh_camera_poses(z, pinhole, std::span(&T, 1), std::span(&out, 1));
          return r.scores[0].scored ? r.scores[0].l2_squared : 1e9;
        },
        [&](const formats::Pose2& p) {
          const auto view = model.render_view(model.camera_pose(p, camera), pinhole);
          return l2_of(localize::inpainted(view, cfg), z);
        },
        [&](const formats::Pose2& p) {
          const auto small = camera.resized(cfg.width, cfg.height);
          return l2_of(render::render_image(*mesh, world->lighting, small, model.camera_pose(p, camera)), z);
        },
        [&](const formats::Pose2& p) {
          cv::Mat full = render::render_image(*mesh, world->lighting, camera, model.camera_pose(p, camera)), small;
          cv::resize(full, small, cv::Size(cfg.width, cfg.height), 0, 0, cv::INTER_AREA);
          return l2_of(small, z);
        }};
    for (int v = 0; v < 4; ++v)
      if (v < 2 || with_mesh) add_frame(acc[v], *truth, fns[v]);
    cv::Mat camera_small;
    cv::resize(w->run.images[f], camera_small, cv::Size(cfg.width, cfg.height), 0, 0, cv::INTER_AREA);
    add_frame(acc[4], *truth, [&](const formats::Pose2& p) {
      return masked_l2(model.render_view(model.camera_pose(p, camera), pinhole), camera_small);
    });
    if (std::getenv("TEXGRID_LANDSCAPE_BANDS")) {  // which image rows pull the minimum along the view axis
      const auto normalized = [&](double fwd) {
        const auto view = model.render_view(model.camera_pose(formats::compose(*truth, {fwd, 0.0, 0.0}), camera), pinhole);
        return localize::normalize_channels(localize::inpainted(view, cfg));
      };
      double best = 1e18, best_fwd = 0;
      for (int i = -6; i <= 6; ++i) {
        const double v = localize::squared_l2(normalized(i * 0.05), z);
        if (v < best) best = v, best_fwd = i * 0.05;
      }
      const cv::Mat a = normalized(0.0), b = normalized(best_fwd);
      fmt::print("  frame {:2} best fwd {:+.2f}: l2 by 8-row band, truth -> best:", f, best_fwd);
      for (int r0 = 0; r0 < cfg.height; r0 += 8) {
        const cv::Rect band(0, r0, cfg.width, std::min(8, cfg.height - r0));
        const double ta = localize::squared_l2(a(band).clone(), z(band).clone());
        const double tb = localize::squared_l2(b(band).clone(), z(band).clone());
        fmt::print(" {:.0f}->{:.0f}", ta, tb);
      }
      fmt::print("\n");
    }

    for (std::size_t k = 0; k < scenes.size(); ++k) {
      add_frame(acc[first_scene + k], *truth, [&](const formats::Pose2& p) {
        const auto view = render::render_voxels(scenes[k], pinhole, model.camera_pose(p, camera), 30.0f);
        return l2_of(localize::inpainted(view, cfg), z);
      });
    }
  }
  fmt::print("lab, {} frames, scanner step {} deg; argmin of l^2 over +-{} m XY (yaw true) and +-{} deg yaw (XY true)\n",
             acc[0].frames, step, kReach, kYawSteps);
  fmt::print("{:>11} | {:>14} | {:>9} | {:>14} | {:>14} | {:>9} | {}\n", "variant", "|argmin| [m]", ">0.1 m", "fwd bias [m]",
             "left bias [m]", "|yaw| deg", "l2(truth)-min");
  for (std::size_t v = 0; v < names.size(); ++v) {
    const Landscape& a = acc[v];
    if (a.frames == 0) continue;
    const double k = std::max(1, a.frames);
    fmt::print("{:>11} | {:>14.3f} | {:>9} | {:>14.3f} | {:>14.3f} | {:>9.2f} | {:.0f}\n", names[v], a.dist_sum / k, a.far,
               a.fwd_sum / k, a.lat_sum / k, a.yaw_abs_sum / k, a.at_truth_excess / k);
  }
  if (std::getenv("TEXGRID_LANDSCAPE_DEPTH")) {
    fmt::print("voxel hit in front of the mesh's, along the mesh surface's normal, at the true poses: mean (mean abs) [cm]\n");
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      fmt::print("{:>11} |", names[first_scene + k]);
      for (const auto& d : depth_acc[k])
        fmt::print(" {:+6.2f} ({:5.2f}) n {:6} |", 100 * d.sum / std::max<std::size_t>(d.n, 1),
                   100 * d.abs_sum / std::max<std::size_t>(d.n, 1), d.n);
      fmt::print("  floor | ceiling | vertical\n");
    }
  }
  return 0;
}
