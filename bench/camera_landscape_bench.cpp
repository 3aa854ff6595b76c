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
//   TEXGRID_LANDSCAPE_MESH=1: the two mesh variants; TEXGRID_LANDSCAPE_DUMP=DIR: per-frame images
//   (camera | mesh | render | inpainted, 64x48 x5); TEXGRID_LANDSCAPE_VERBOSE=1: per-frame minima.
// Then the scene variants d<lone depth>/<two-layer depth>[s: patchworks][v: vertical faces too].
#include <fmt/format.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
  if (n < mask.total() / 2) return 1e9;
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
  auto w = test::simulate_camera_world(world_file, {.angular_step_deg = step, .max_stations = stations, .max_frames = frames});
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
  // Before the landscape study; one-sided faces only; the default; the sim lab's best (fails on SUN3D).
  const Depths depths[] = {{0.0, 0.0, false, false, false}, {0.0, 0.0, false, false, true}, {0.5, 1.0, false, false, true},
                           {0.5, 1.0, true, true, true}};
  const auto scene_of = [&](const Depths& d) {
    auto in = localize::scene_input(w->grid);
    in.surface_depth_voxels = d.single, in.double_layer_depth_voxels = d.twofold;
    in.surface_steps = d.steps, in.vertical_depths = d.vertical, in.one_sided_faces = d.one_sided;
    return render::VoxelScene::build(in).value();
  };
  const auto name_of = [](const Depths& d) {
    return fmt::format("d{:.1f}/{:.1f}{}{}{}", d.single, d.twofold, d.steps ? "s" : "", d.vertical ? "v" : "",
                       d.one_sided ? "" : " 2-sided");
  };
  if (const char* seeds_env = std::getenv("TEXGRID_LANDSCAPE_TRACK")) {  // the filter itself, 50 particles
    const int seeds = std::atoi(seeds_env);
    const char* only = std::getenv("TEXGRID_LANDSCAPE_ONLY");  // one variant: its index
    for (std::size_t k = 0; k < std::size(depths); ++k) {
      if (only != nullptr && std::size_t(std::atoi(only)) != k) continue;
      const Depths& d = depths[k];
      localize::CameraModelConfig config;
      if (const char* s2 = std::getenv("TEXGRID_LANDSCAPE_SIGMA2")) config.score.sigma2 = std::atof(s2);
      const localize::CameraSensorModel m(scene_of(d), test::in_memory_images(w->run, config));
      double mean = 0, max = 0, delayed = 0;
      for (int seed = 1; seed <= seeds; ++seed) {
        const auto r = test::run_filter(*w, m, test::fixed_filter(50), std::uint64_t(seed));
        const auto e = test::errors(r.best, w->run.log.groundtruth);
        if (!e) continue;
        mean += e->mean_xy / seeds, max = std::max(max, e->max_xy);
        if (std::getenv("TEXGRID_LANDSCAPE_VERBOSE")) {  // where along the run the error grows
          fmt::print("  seed {} error per update [cm]:", seed);
          for (std::size_t i = 0; i < r.best.size(); ++i) {
            const auto t = localize::pose_at(w->run.log.groundtruth, r.best[i].t, 0.05);
            if (t) fmt::print(" {:.0f}", 100 * std::hypot(r.best[i].pose.translation().x() - t->x, r.best[i].pose.translation().y() - t->y));
          }
          fmt::print("\n");
        }
        for (std::size_t i = 1; i < r.steps.size(); ++i) delayed += r.steps[i].stats.resampling_delayed ? 1.0 / seeds : 0.0;
      }
      fmt::print("track {:>11}: {} seeds, 50 particles, camera vs truth: mean {:.3f} m, max {:.3f} m, {:.1f} of {} updates delayed\n",
                 name_of(d), seeds, mean, max, delayed, w->run.log.scans.size() - 1);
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
