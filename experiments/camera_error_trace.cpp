// Where the camera filter's tracking error comes from: the simulated lab or hallway loop, 50
// particles, the paper's model (inpainting, best lineage), one line per filter variant with the
// best lineage's and the weighted mean's errors split into along-track, cross-track and yaw, and
// (--trace) the per-update errors. For tuning on simulator seeds 1-3 (the test set 11-13 is
// camera_sim_test's and camera_paper_bench's; docs/experiments.md, "Where the camera's tracking
// error comes from").
// Run by hand: build/experiments/camera_error_trace [--world lab|hallway] [--sim-seed S]
//   [--particles N] [--filter-seeds K] [--trace] VARIANT...
// VARIANT: comma-separated key=value (empty: the defaults): ms=k (every Eliazar-Parr spread times
// k), fit=1 (the spreads fitted on the lab's and hallway's robot runs, simulator seeds 1-3), ess=f
// (target N_eff fraction), const=s2 (constant sigma^2), neff=f (resample when N_eff < f N), start=k
// (start draws per particle the first image weighs, CameraModelConfig::tracking_candidates).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "testing/camera_sim.hpp"
#include "testing/data_paths.hpp"

namespace {

using namespace texgrid;
using Clock = std::chrono::steady_clock;

struct Variant {
  std::string name;
  double motion_scale = 1.0;
  localize::CameraScoreConfig score;
  double resample_neff = 1.0;
  bool fitted = false;  ///< the spreads fitted on the lab's and hallway's simulator seeds 1-3 (times motion_scale)
  std::size_t start_candidates = localize::CameraModelConfig{}.tracking_candidates;
};

Variant parse_variant(const std::string& spec) {
  Variant v;
  v.name = spec.empty() ? "default" : spec;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = item.substr(0, eq);
    const double value = std::atof(item.c_str() + eq + 1);
    if (key == "ms") v.motion_scale = value;
    if (key == "ess") v.score.target_ess_fraction = value;
    if (key == "const") v.score.temperature = localize::Temperature::kConstant, v.score.sigma2 = value;
    if (key == "neff") v.resample_neff = value;
    if (key == "fit") v.fitted = value != 0.0;
    if (key == "start") v.start_candidates = std::size_t(std::max(1.0, value));
  }
  return v;
}

localize::EliazarParrConfig scaled_motion(double k, localize::EliazarParrConfig c = {}) {
  c.sigma_dd *= k, c.sigma_dt *= k, c.sigma_cd *= k, c.sigma_ct *= k, c.sigma_td *= k, c.sigma_tt *= k;
  return c;
}

/// Errors of one trajectory against the truth, in the truth's frame.
struct Split {
  double mean_xy = 0, max_xy = 0, along = 0, cross = 0, yaw_deg = 0;  // means of |.|
  std::size_t n = 0;
  std::vector<double> per_step;
};

Split split(const formats::Trajectory& estimate, const formats::Trajectory& truth) {
  Split s;
  for (const auto& p : estimate) {
    const auto t = localize::pose_at(truth, p.t, 0.05);
    if (!t) continue;
    const auto e = formats::to_pose2(p.pose);
    const double dx = e.x - t->x, dy = e.y - t->y;
    const double along = std::cos(t->yaw) * dx + std::sin(t->yaw) * dy;
    const double cross = -std::sin(t->yaw) * dx + std::cos(t->yaw) * dy;
    const double xy = std::hypot(dx, dy);
    s.mean_xy += xy, s.max_xy = std::max(s.max_xy, xy), s.along += std::abs(along), s.cross += std::abs(cross);
    s.yaw_deg += std::abs(formats::wrap_angle(e.yaw - t->yaw)) * 180.0 / M_PI;
    s.per_step.push_back(xy);
    ++s.n;
  }
  if (s.n > 0) s.mean_xy /= double(s.n), s.along /= double(s.n), s.cross /= double(s.n), s.yaw_deg /= double(s.n);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world = "lab";
  std::uint64_t sim_seed = 1;
  std::size_t particles = 50;
  int filter_seeds = 1;
  bool trace = false;
  std::vector<std::string> specs;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (std::strcmp(argv[i], "--world") == 0 && more) world = argv[++i];
    else if (std::strcmp(argv[i], "--sim-seed") == 0 && more) sim_seed = std::uint64_t(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--particles") == 0 && more) particles = std::size_t(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--filter-seeds") == 0 && more) filter_seeds = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--trace") == 0) trace = true;
    else specs.emplace_back(argv[i]);
  }
  if (specs.empty()) specs.emplace_back("");
  const auto t0 = Clock::now();
  const std::string worlds = testing::sample_data("worlds").string() + "/";
  auto w = test::simulate_camera_world(worlds + world + ".yaml", {.angular_step_deg = 0.6, .seed = sim_seed});
  if (!w) {
    fmt::print(stderr, "{}: {}\n", world, w.error().message);
    return 1;
  }
  const auto dr = test::errors(test::run_filter(*w, localize::LikelihoodFieldModel(w->floor), test::fixed_filter(1), 1)
                                   .dead_reckoning,
                               w->run.log.groundtruth);
  fmt::print("{} simulator seed {}: {} frames, prepared in {:.0f} s; dead reckoning mean {:.3f} max {:.3f} m\n", world,
             sim_seed, w->run.log.scans.size(), std::chrono::duration<double>(Clock::now() - t0).count(),
             dr ? dr->mean_xy : 0.0, dr ? dr->max_xy : 0.0);
  const auto scene_in = localize::scene_input(w->grid);
  std::optional<localize::EliazarParrConfig> fitted;
  for (const auto& spec : specs) {
    const Variant v = parse_variant(spec);
    localize::CameraModelConfig config;
    config.score = v.score;
    config.tracking_candidates = v.start_candidates;
    const localize::CameraSensorModel camera(render::VoxelScene::build(scene_in).value(),
                                             test::in_memory_images(w->run, config));
    if (v.fitted && !fitted) {
      auto f = test::fitted_motion({worlds + "lab.yaml", worlds + "hallway.yaml"}, {1, 2, 3});
      if (!f) {
        fmt::print(stderr, "motion fit: {}\n", f.error().message);
        return 1;
      }
      fitted = *f;
      fmt::print("fitted on lab + hallway seeds 1-3: sigma_dd {:.4f} dt {:.4f} cd {:.4f} ct {:.4f} td {:.4f} tt {:.4f}\n",
                 f->sigma_dd, f->sigma_dt, f->sigma_cd, f->sigma_ct, f->sigma_td, f->sigma_tt);
    }
    const localize::EliazarParrMotionModel motion(
        scaled_motion(v.motion_scale, v.fitted ? *fitted : localize::EliazarParrConfig{}));
    double bm = 0, bx = 0, ba = 0, bc = 0, by = 0, wm = 0, wx = 0, delayed = 0;
    for (int seed = 1; seed <= filter_seeds; ++seed) {
      auto lc = test::fixed_filter(particles);
      lc.filter.resample_neff_fraction = v.resample_neff;
      lc.estimate = localize::PoseEstimate::weighted_mean;
      const auto& log = w->run.log;
      const auto initial =
          localize::pose_at(log.groundtruth, log.scans.front().t, 0.5).value_or(log.scans.front().robot_pose);
      const auto r = localize::run_localization(log, w->floor, motion, camera, lc, initial, std::uint64_t(seed));
      const Split b = split(r.best, log.groundtruth), m = split(r.mean, log.groundtruth);
      const double k = 1.0 / filter_seeds;
      bm += k * b.mean_xy, bx = std::max(bx, b.max_xy), ba += k * b.along, bc += k * b.cross, by += k * b.yaw_deg;
      wm += k * m.mean_xy, wx = std::max(wx, m.max_xy);
      for (std::size_t i = 1; i < r.steps.size(); ++i) delayed += r.steps[i].stats.resampling_delayed ? k : 0.0;
      if (trace) {
        fmt::print("  seed {} best/mean err [cm], delayed *, n_eff:", seed);
        for (std::size_t i = 0; i < b.per_step.size() && i < m.per_step.size() && i < r.steps.size(); ++i)
          fmt::print(" {:.0f}/{:.0f}{}{:.0f}", 100 * b.per_step[i], 100 * m.per_step[i],
                     r.steps[i].stats.resampling_delayed ? "*" : ":", r.steps[i].stats.n_eff);
        fmt::print("\n");
      }
    }
    fmt::print("{:>24}: best lineage mean {:.3f} max {:.3f} (along {:.3f} cross {:.3f} m, yaw {:.2f} deg); weighted mean "
               "{:.3f} / {:.3f}; {:.1f} delayed\n",
               v.name, bm, bx, ba, bc, by, wm, wx, delayed);
    std::fflush(stdout);
  }
  return 0;
}
