#include "experiments/camera_landscape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <span>
#include <vector>

#include "experiments/camera_scene_variants.hpp"
#include "render/camera.hpp"

namespace texgrid::bench {
namespace {

constexpr double kReach = 0.30, kXyStep = 0.05;   ///< [m] XY offsets on a grid of +-kReach
constexpr int kYawSteps = 8;                      ///< yaw offsets of +-kYawSteps degrees

struct Landscape {
  double dist_sum = 0, fwd_sum = 0, lat_sum = 0, yaw_abs_sum = 0, yaw_sum = 0, at_truth_excess = 0;
  int frames = 0, far = 0;
};

using ScoreFn = std::function<double(const formats::Pose2&)>;

void add_frame(Landscape& acc, const formats::Pose2& truth, const ScoreFn& l2, bool verbose) {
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
  if (verbose)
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

/// What every frame's scoring needs: the run, the world's mesh, the map's model and its camera.
struct Study {
  const test::CameraSimWorld& w;
  const render::TriangleScene& mesh;
  const render::Lighting& lighting;
  const localize::CameraSensorModel& model;
  formats::CameraConfig camera;     ///< the run's
  localize::CameraScoreConfig cfg;  ///< the model's
  render::Pinhole pinhole;          ///< at scoring size
  formats::Pose3 camera_pose(const formats::Pose2& robot) const { return model.camera_pose(robot, camera); }
};

/// One robot frame at its true pose.
struct Frame {
  std::size_t index = 0;  ///< into the run's images
  formats::Pose2 truth;
  cv::Mat z;  ///< the camera image, normalized at scoring size
};

/// camera | mesh | render | inpainted at scoring size, 5 times enlarged, as DIR/frame_NN.png.
void dump_frame(const Study& s, const Frame& f, const std::string& dir) {
  cv::Mat cam_small, mesh_small;
  cv::resize(s.w.run.images[f.index], cam_small, cv::Size(s.cfg.width, s.cfg.height), 0, 0, cv::INTER_AREA);
  mesh_small = render::render_image(s.mesh, s.lighting, s.camera.resized(s.cfg.width, s.cfg.height), s.camera_pose(f.truth));
  const auto view = s.model.render_view(s.camera_pose(f.truth), s.pinhole);
  cv::Mat row, big;
  cv::hconcat(std::vector<cv::Mat>{cam_small, mesh_small, render::debug_image(view), localize::inpainted(view, s.cfg)}, row);
  cv::resize(row, big, row.size() * 5, 0, 0, cv::INTER_NEAREST);
  cv::imwrite(fmt::format("{}/frame_{:02d}.png", dir, f.index), big);
}

/// The model, point, mesh-point and mesh-area (with_mesh) and masked variants, acc[0..4].
void add_model_frames(const Study& s, const Frame& f, const LandscapeOptions& o, std::span<Landscape> acc) {
  const ScoreFn fns[4] = {
      [&](const formats::Pose2& p) {
        const formats::Pose3 T = s.camera_pose(p);
        double out = 0;
        const auto r = s.model.weigh_camera_poses(f.z, s.pinhole, std::span(&T, 1), std::span(&out, 1));
        return r.scores[0].scored ? r.scores[0].l2_squared : 1e9;
      },
      [&](const formats::Pose2& p) {
        const auto view = s.model.render_view(s.camera_pose(p), s.pinhole);
        return l2_of(localize::inpainted(view, s.cfg), f.z);
      },
      [&](const formats::Pose2& p) {
        const auto small = s.camera.resized(s.cfg.width, s.cfg.height);
        return l2_of(render::render_image(s.mesh, s.lighting, small, s.camera_pose(p)), f.z);
      },
      [&](const formats::Pose2& p) {
        cv::Mat full = render::render_image(s.mesh, s.lighting, s.camera, s.camera_pose(p)), small;
        cv::resize(full, small, cv::Size(s.cfg.width, s.cfg.height), 0, 0, cv::INTER_AREA);
        return l2_of(small, f.z);
      }};
  for (int v = 0; v < 4; ++v)
    if (v < 2 || o.mesh) add_frame(acc[v], f.truth, fns[v], o.verbose);
  cv::Mat camera_small;
  cv::resize(s.w.run.images[f.index], camera_small, cv::Size(s.cfg.width, s.cfg.height), 0, 0, cv::INTER_AREA);
  add_frame(acc[4], f.truth, [&](const formats::Pose2& p) {
    return masked_l2(s.model.render_view(s.camera_pose(p), s.pinhole), camera_small);
  }, o.verbose);
}

/// Which image rows pull the minimum along the view axis: l^2 by 8-row band, truth -> best forward offset.
void print_bands(const Study& s, const Frame& f) {
  const auto normalized = [&](double fwd) {
    const auto view = s.model.render_view(s.camera_pose(formats::compose(f.truth, {fwd, 0.0, 0.0})), s.pinhole);
    return localize::normalize_channels(localize::inpainted(view, s.cfg));
  };
  double best = 1e18, best_fwd = 0;
  for (int i = -6; i <= 6; ++i) {
    const double v = localize::squared_l2(normalized(i * 0.05), f.z);
    if (v < best) best = v, best_fwd = i * 0.05;
  }
  const cv::Mat a = normalized(0.0), b = normalized(best_fwd);
  fmt::print("  frame {:2} best fwd {:+.2f}: l2 by 8-row band, truth -> best:", f.index, best_fwd);
  for (int r0 = 0; r0 < s.cfg.height; r0 += 8) {
    const cv::Rect band(0, r0, s.cfg.width, std::min(8, s.cfg.height - r0));
    const double ta = localize::squared_l2(a(band).clone(), f.z(band).clone());
    const double tb = localize::squared_l2(b(band).clone(), f.z(band).clone());
    fmt::print(" {:.0f}->{:.0f}", ta, tb);
  }
  fmt::print("\n");
}

void print_table(std::span<const std::string> names, std::span<const Landscape> acc, double step_deg) {
  fmt::print("lab, {} frames, scanner step {} deg; argmin of l^2 over +-{} m XY (yaw true) and +-{} deg yaw (XY true)\n",
             acc[0].frames, step_deg, kReach, kYawSteps);
  fmt::print("{:>11} | {:>14} | {:>9} | {:>14} | {:>14} | {:>9} | {}\n", "variant", "|argmin| [m]", ">0.1 m", "fwd bias [m]",
             "left bias [m]", "|yaw| deg", "l2(truth)-min");
  for (std::size_t v = 0; v < names.size(); ++v) {
    const Landscape& a = acc[v];
    if (a.frames == 0) continue;
    const double k = std::max(1, a.frames);
    fmt::print("{:>11} | {:>14.3f} | {:>9} | {:>14.3f} | {:>14.3f} | {:>9.2f} | {:.0f}\n", names[v], a.dist_sum / k, a.far,
               a.fwd_sum / k, a.lat_sum / k, a.yaw_abs_sum / k, a.at_truth_excess / k);
  }
}

void print_depth_errors(std::span<const std::string> names, const std::vector<std::array<DepthError, 3>>& acc) {
  fmt::print("voxel hit in front of the mesh's, along the mesh surface's normal, at the true poses: mean (mean abs) [cm]\n");
  for (std::size_t k = 0; k < acc.size(); ++k) {
    fmt::print("{:>11} |", names[k]);
    for (const auto& d : acc[k])
      fmt::print(" {:+6.2f} ({:5.2f}) n {:6} |", 100 * d.sum / std::max<std::size_t>(d.n, 1),
                 100 * d.abs_sum / std::max<std::size_t>(d.n, 1), d.n);
    fmt::print("  floor | ceiling | vertical\n");
  }
}

}  // namespace

void print_landscape(const test::CameraSimWorld& w, const render::TriangleScene& mesh, const render::Lighting& lighting,
                     const localize::CameraSensorModel& model, const LandscapeOptions& o) {
  const auto& log = w.run.log;
  const Study s{w, mesh, lighting, model, *log.camera, model.config().score, model.scoring_camera(*log.camera)};
  std::vector<render::VoxelScene> scenes;
  std::vector<std::string> names = {"model", "point", "mesh-point", "mesh-area", "masked"};
  for (const SceneVariant& v : scene_variants()) {
    scenes.push_back(build_scene(w.grid, v));
    names.push_back(variant_name(v));
  }
  const std::size_t first_scene = names.size() - scenes.size();
  std::vector<Landscape> acc(names.size());
  std::vector<std::array<DepthError, 3>> depth_acc(scenes.size());
  for (std::size_t i = o.first_frame; i < log.images.size(); ++i) {
    const auto truth = localize::pose_at(log.groundtruth, log.images[i].t, 0.05);
    if (!truth) continue;
    const Frame f{i, *truth, localize::scoring_image(w.run.images[i], s.cfg)};
    if (o.dump_dir) dump_frame(s, f, *o.dump_dir);
    if (o.depth) depth_errors(mesh, scenes, s.pinhole, s.camera_pose(f.truth), depth_acc);
    add_model_frames(s, f, o, std::span(acc).first(first_scene));
    if (o.bands) print_bands(s, f);
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      add_frame(acc[first_scene + k], f.truth, [&](const formats::Pose2& p) {
        const auto view = render::render_voxels(scenes[k], s.pinhole, s.camera_pose(p), 30.0f);
        return l2_of(localize::inpainted(view, s.cfg), f.z);
      }, o.verbose);
    }
  }
  print_table(names, acc, o.scanner_step_deg);
  if (o.depth) print_depth_errors(std::span(names).subspan(first_scene), depth_acc);
}

}  // namespace texgrid::bench
