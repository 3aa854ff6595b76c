// The seed paper's camera-localization experiments (section VI) on the simulated lab and
// hallway, printed beside the paper's numbers: camera vs laser XY disagreement of the best-lineage
// trajectories for 12, 25, 50 and 100 particles x six seeds (Fig. 3: mean over all poses of the six
// runs, max over them), the smallest particle count that tracks the whole run in all six seeds,
// the kidnapped robot with 1,000 particles (convergence update) in the hallway and in the changed
// ("new") hallway, and camera vs laser tracking there with 100 particles.
// Map: every station at --step degrees (default 0.3, the sim's demo density; the paper-scale full
// preset is 0.06), ground-truth station poses; the whole robot loop.
// Run by hand: build-*/experiments/camera_paper_bench [--step DEG] [--seeds N] [--sim-seed S] (S: the
// simulator's scan and robot noise, default 11, of the test set 11-13; 1-3 were tuned on)
// (TEXGRID_CONSTANT_SIGMA2=1: the constant sigma^2 instead of the per-update temperature;
// TEXGRID_SIGMA2_ONLY=1: the lab's sigma^2 from data only; TEXGRID_HALLWAY_ONLY=1: the hallway
// rows only; TEXGRID_LAB_ONLY=1: the lab's table only; TEXGRID_VOXEL_FACES=1: the map drawn on the voxels' own faces, two-sided, as before;
// TEXGRID_FITTED_SURFACES=1: each voxel drawn as its fitted plane (VoxelSceneInput::fitted_surfaces);
// TEXGRID_GLOBAL_CANDIDATES=K: the kidnapped runs start from 1,000 x K uniform poses, resampled to
// 1,000 at the first update (default: the camera model's 40; 1 = the paper's 1,000 uniform poses); TEXGRID_KIDNAPPED_ONLY=N: only the hallway's kidnapped run, for seeds
// 7, 1, 2, ... (N of them), with its convergence update per seed; TEXGRID_KIDNAPPED_DIAG=1: each
// kidnapped run taken apart per update (experiments/camera_kidnapped.hpp: l^2 as the model scored it,
// log-weight gaps in the update's own temperature) and the l^2 at the truth against yaw and
// position offsets; TEXGRID_GLOBAL_NEFF=f: the kidnapped runs resample only when
// N_eff < f N (default 1: every update, as the paper); TEXGRID_GLOBAL_EXPONENT=b: the kidnapped runs
// weigh with p^b, i.e. sigma^2 / b; TEXGRID_KIDNAPPED_TRACK=1: those runs start from the known pose;
// TEXGRID_CAMERA_GAPS=mask: the camera scores its textured pixels only, GapScoring::kMask;
// TEXGRID_FITTED_MOTION=1: every filter (camera and laser) with the Eliazar-Parr spreads fitted on
// the lab's and hallway's robot runs of simulator seeds 1-3, test::fitted_motion, instead of the defaults;
// TEXGRID_START_CANDIDATES=K: tracking runs weigh K start draws per particle at the first image,
// CameraModelConfig::tracking_candidates; TEXGRID_TEMPERATURE_WINDOW=W: the run's sigma^2 the median over
// its latest W updates, CameraScoreConfig::temperature_window; TEXGRID_UPDATE_SIGMA2=1: each update's
// own sigma^2, Temperature::kEffectiveSampleSize)
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "experiments/camera_kidnapped.hpp"
#include "testing/camera_sim.hpp"
#include "testing/data_paths.hpp"

namespace {

using namespace texgrid;
using Clock = std::chrono::steady_clock;

const std::string kWorlds = texgrid::testing::sample_data("worlds").string() + "/";
constexpr double kTrackedMaxError = 0.5;  ///< [m] a run "tracks" when its best lineage never strays further from truth

struct Filters {
  test::CameraSimWorld world;
  std::optional<localize::CameraSensorModel> camera;
  std::optional<localize::LikelihoodFieldModel> laser;
};

/// Simulates a world and sets up both sensor models over the one map (the paper's point).
std::uint64_t g_sim_seed = 11;  ///< --sim-seed: 11-13 are the test set, 1-3 the tuning set (docs/experiments.md)
localize::EliazarParrConfig g_motion;  ///< every filter's motion spreads (TEXGRID_FITTED_MOTION)

std::unique_ptr<Filters> prepare(const std::string& map_world, double step, const std::string& run_world = {}) {
  const auto t0 = Clock::now();
  auto w = test::simulate_camera_world(kWorlds + map_world, {.angular_step_deg = step, .seed = g_sim_seed},
                                       run_world.empty() ? "" : kWorlds + run_world);
  if (!w) {
    fmt::print(stderr, "{}: {}\n", map_world, w.error().message);
    std::exit(1);
  }
  auto f = std::make_unique<Filters>();
  f->world = std::move(*w);
  auto in = localize::scene_input(f->world.grid);
  if (std::getenv("TEXGRID_VOXEL_FACES") != nullptr)  // the voxels' own faces, two-sided (before the landscape study)
    in.surface_depth_voxels = in.double_layer_depth_voxels = 0.0, in.one_sided_faces = false;
  if (std::getenv("TEXGRID_FITTED_SURFACES") != nullptr) in.fitted_surfaces = true;
  localize::CameraModelConfig config;
  if (const char* gaps = std::getenv("TEXGRID_CAMERA_GAPS"); gaps != nullptr && std::strcmp(gaps, "mask") == 0)
    config.score.gaps = localize::GapScoring::kMask;
  if (std::getenv("TEXGRID_CONSTANT_SIGMA2") != nullptr) config.score.temperature = localize::Temperature::kConstant;
  if (const char* window = std::getenv("TEXGRID_TEMPERATURE_WINDOW"))
    config.score.temperature_window = std::size_t(std::max(0, std::atoi(window)));
  if (std::getenv("TEXGRID_UPDATE_SIGMA2") != nullptr) config.score.temperature = localize::Temperature::kEffectiveSampleSize;
  if (const char* k = std::getenv("TEXGRID_START_CANDIDATES")) config.tracking_candidates = std::size_t(std::max(1, std::atoi(k)));
  f->camera.emplace(render::VoxelScene::build(in).value(), test::in_memory_images(f->world.run, config));
  f->laser.emplace(f->world.floor);
  fmt::print("{}{}: {} occupied voxels, {} robot frames, {} riser faces; prepared in {:.0f} s\n", map_world,
             run_world.empty() ? "" : " (robot in " + run_world + ")", f->world.grid.occupied().size(),
             f->world.run.log.scans.size(), f->camera->scene().stats().riser_faces,
             std::chrono::duration<double>(Clock::now() - t0).count());
  return f;
}

std::size_t delayed(const localize::LocalizationResult& r) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) n += r.steps[i].stats.resampling_delayed ? 1 : 0;
  return n;
}

struct Cell {
  double mean_sum = 0, max = 0, truth_mean_sum = 0, truth_max = 0, laser_truth_mean_sum = 0, delayed_sum = 0;
  double weighted_truth_mean_sum = 0, weighted_truth_max = 0;
  int runs = 0, tracked = 0;
};

std::string fmt_step(const std::optional<std::size_t>& s) { return s ? std::to_string(*s) : "never"; }

/// Kidnapped robot: 1,000 particles uniform over the floor map's free space, first 40 frames.
std::optional<std::size_t> kidnapped(const Filters& f, std::uint64_t seed, std::size_t& updates) {
  test::CameraSimWorld w;  // the log cut to its first 40 frames (images stay indexed as before)
  w.floor = f.world.floor;
  w.run.log = f.world.run.log;
  if (w.run.log.scans.size() > 40) w.run.log.scans.resize(40);
  // TEXGRID_KIDNAPPED_TRACK: the same run from the known start (the ceiling a global run can reach).
  auto config = test::fixed_filter(1000, std::getenv("TEXGRID_KIDNAPPED_TRACK") == nullptr);
  if (const char* c = std::getenv("TEXGRID_GLOBAL_CANDIDATES")) config.global_candidates = std::size_t(std::atoi(c));
  if (const char* c = std::getenv("TEXGRID_GLOBAL_NEFF")) config.filter.resample_neff_fraction = std::atof(c);
  const char* exponent = std::getenv("TEXGRID_GLOBAL_EXPONENT");
  const bench::RecordingSensor sensor(*f.camera, exponent != nullptr ? std::atof(exponent) : 1.0);
  const auto r = test::run_filter(w, sensor, config, seed, g_motion);
  if (std::getenv("TEXGRID_KIDNAPPED_DIAG") != nullptr) {
    bench::print_kidnapped_diagnosis(*f.camera, w.run.log, sensor, r);
    bench::print_offset_sensitivity(*f.camera, w.run.log, sensor, {1, 10, 20, 30});
  }
  updates = r.steps.size() - 1;
  // Per update: weight within 0.5 m of the truth / delayed (d) / zero-weight particles.
  fmt::print("  kidnapped per update: weight within 0.5 m of the truth / delayed / zero-weight particles:");
  for (std::size_t i = 1; i < r.steps.size(); ++i)
    fmt::print(" {:.2f}/{}/{}", r.steps[i].weight_near_truth.value_or(0.0), r.steps[i].stats.resampling_delayed ? "d" : "-",
               r.steps[i].stats.zero_weight);
  fmt::print("\n");
  if (r.convergence_step && !r.stays_converged)
    fmt::print("  reached {} within {} m at update {} but fell below it later\n", config.converged_weight,
               config.converged_radius, *r.convergence_step);
  // The paper's "single particle cluster": the weight within 1 m of the truth (from the record).
  const auto share = bench::likelihood_share_near_truth(w.run.log, sensor, 1.0);
  std::optional<std::size_t> cluster;
  for (std::size_t k = 0; k < share.size(); ++k) {
    if (share[k] < config.converged_weight) cluster.reset();
    else if (!cluster) cluster = k + 1;
  }
  fmt::print("  {} of the weight within 1 m of the truth from update {} on\n", config.converged_weight, fmt_step(cluster));
  return r.stays_converged ? r.convergence_step : std::nullopt;
}

/// sigma^2 from data: at every 4th lab frame, l^2 of 64 poses drawn around the true pose (0.1 m,
/// 3 deg: a tracking cloud). log w = -l^2 / 2 sigma^2, so sigma^2 = sd(l^2) / 2 gives the cloud a
/// log-weight spread of 1: informative (a pose 1 sd worse weighs e^-1 as much) without collapsing
/// the set onto one particle. Prints the median over frames of sd(l^2) and of l^2 at the truth.
void sigma2_from_data(const Filters& lab, const char* name = "lab") {
  const auto& log = lab.world.run.log;
  const auto& model = *lab.camera;
  const auto camera = model.camera_for(localize::Observation{0.0, nullptr, nullptr, &log});
  const auto pinhole = model.scoring_camera(camera);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> dxy(0.0, 0.1), dyaw(0.0, 3.0 * M_PI / 180.0);
  std::vector<double> sds, at_truth;
  for (std::size_t i = 0; i < log.images.size(); i += 4) {
    const auto truth = localize::pose_at(log.groundtruth, log.images[i].t, 0.05);
    if (!truth) continue;
    const cv::Mat z = localize::scoring_image(lab.world.run.images[i], model.config().score);
    std::vector<double> l2;
    for (int k = 0; k <= 64; ++k) {
      formats::Pose2 p = *truth;
      if (k > 0) p.x += dxy(rng), p.y += dxy(rng), p.yaw += dyaw(rng);
      const auto view = model.render_view(model.camera_pose(p, camera), pinhole);
      localize::ParticleScore s = localize::classify(view, model.config().score);
      localize::score(s, view, z, model.config().score);
      if (!s.scored) continue;
      (k == 0 ? at_truth : l2).push_back(s.l2_squared);
    }
    if (l2.size() < 8) continue;
    double mean = 0, var = 0;
    for (double v : l2) mean += v / double(l2.size());
    for (double v : l2) var += (v - mean) * (v - mean) / double(l2.size() - 1);
    sds.push_back(std::sqrt(var));
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  fmt::print("sigma^2 from data: {} {} frames, median sd(l^2) over a 0.1 m / 3 deg cloud {:.0f}, median l^2 at the "
             "truth {:.0f} (of 9216 values; unrelated images ~18432) -> sigma^2 = sd / 2 = {:.0f} (default {})\n",
             sds.size(), name, median(sds), median(at_truth), median(sds) / 2.0, model.config().score.sigma2);
}

void lab_table(const Filters& lab, int seeds) {
  const std::size_t counts[] = {3, 6, 12, 25, 50, 100};
  std::map<std::size_t, Cell> cells;
  for (const std::size_t n : counts) {
    for (int s = 1; s <= seeds; ++s) {
      const auto cam = test::run_filter(lab.world, *lab.camera, test::fixed_filter(n), std::uint64_t(s), g_motion);
      const auto las = test::run_filter(lab.world, *lab.laser, test::fixed_filter(n), std::uint64_t(s), g_motion);
      const auto d = test::errors(cam.best, las.best);
      const auto t = test::errors(cam.best, lab.world.run.log.groundtruth);
      const auto lt = test::errors(las.best, lab.world.run.log.groundtruth);
      const auto wt = test::errors(cam.mean, lab.world.run.log.groundtruth);
      if (!d || !t || !lt || !wt) continue;
      Cell& c = cells[n];
      c.weighted_truth_mean_sum += wt->mean_xy, c.weighted_truth_max = std::max(c.weighted_truth_max, wt->max_xy);
      c.mean_sum += d->mean_xy, c.max = std::max(c.max, d->max_xy);
      c.truth_mean_sum += t->mean_xy, c.truth_max = std::max(c.truth_max, t->max_xy);
      c.laser_truth_mean_sum += lt->mean_xy, c.delayed_sum += double(delayed(cam));
      ++c.runs;
      c.tracked += t->max_xy <= kTrackedMaxError ? 1 : 0;
    }
  }
  const auto dead =
      test::errors(test::run_filter(lab.world, *lab.laser, test::fixed_filter(1), 1, g_motion).dead_reckoning,
                   lab.world.run.log.groundtruth);
  fmt::print("\nFig. 3, lab, simulator seed {}: camera vs laser disagreement (best lineage, filter seeds 1-{} each; paper "
             "read off Fig. 3); dead reckoning vs truth mean {:.3f} m, max {:.3f} m\n",
             g_sim_seed, seeds, dead ? dead->mean_xy : 0.0, dead ? dead->max_xy : 0.0);
  fmt::print("{:>9} | {:>9} | {:>8} | {:>16} | {:>14} | {:>19} | {:>14} | {:>7} | {:>7} | {}\n", "particles", "mean [m]",
             "max [m]", "camera-truth mean", "camera-truth max", "weighted-truth mean/max", "laser-truth mean", "delayed",
             "tracked", "paper");
  std::optional<std::size_t> minimum;
  for (const std::size_t n : counts) {
    const Cell& c = cells[n];
    if (c.runs == 0) continue;
    const double k = c.runs;
    const char* paper = n == 50 ? "< 0.34 mean (one robot width), < 0.68 max" : n == 12 ? "fewest that track" : "";
    fmt::print("{:>9} | {:>9.3f} | {:>8.3f} | {:>16.3f} | {:>14.3f} | {:>9.3f} / {:>7.3f} | {:>14.3f} | {:>7.1f} | {:>4}/{:<2} | {}\n",
               n, c.mean_sum / k, c.max, c.truth_mean_sum / k, c.truth_max, c.weighted_truth_mean_sum / k,
               c.weighted_truth_max, c.laser_truth_mean_sum / k, c.delayed_sum / k, c.tracked, c.runs, paper);
    if (!minimum && c.tracked == c.runs) minimum = n;
  }
  fmt::print("fewest particles tracking the whole lab run in every seed (max error <= {} m): {} (paper: 12)\n",
             kTrackedMaxError, minimum ? std::to_string(*minimum) : "none of these");
}

void hallway_rows(const Filters& f, const char* name, const char* paper_kidnapped, const char* paper_tracking) {
  std::size_t updates = 0;
  const auto step = kidnapped(f, 7, updates);
  fmt::print("{:<13} kidnapped, 1000 particles: converged at update {} of {} | paper: {}\n", name, fmt_step(step), updates,
             paper_kidnapped);
  const auto cam = test::run_filter(f.world, *f.camera, test::fixed_filter(100), 1, g_motion);
  const auto las = test::run_filter(f.world, *f.laser, test::fixed_filter(100), 1, g_motion);
  const auto d = test::errors(cam.best, las.best);
  const auto t = test::errors(cam.best, f.world.run.log.groundtruth);
  const auto dr = test::errors(cam.dead_reckoning, f.world.run.log.groundtruth);
  if (!d || !t || !dr) return;
  fmt::print("{:<13} tracking, 100 particles: camera vs laser mean {:.3f} m, max {:.3f} m; camera vs truth mean {:.3f} m, "
             "max {:.3f} m; dead reckoning vs truth mean {:.3f} m, max {:.3f} m; {} of {} updates delayed | paper: {}\n",
             name, d->mean_xy, d->max_xy, t->mean_xy, t->max_xy, dr->mean_xy, dr->max_xy, delayed(cam), cam.steps.size() - 1,
             paper_tracking);
}

/// TEXGRID_KIDNAPPED_ONLY: the hallway's kidnapped run alone, for seeds 7, 1, 2, ...
void kidnapped_seeds(double step, int seeds) {
  const auto hallway = prepare("hallway.yaml", step);
  if (std::getenv("TEXGRID_KIDNAPPED_DIAG") != nullptr) sigma2_from_data(*hallway, "hallway");
  std::vector<std::uint64_t> list;  // TEXGRID_KIDNAPPED_SEEDS=a,b,...: these filter seeds instead
  for (int k = 0; k < seeds; ++k) list.push_back(k == 0 ? 7 : std::uint64_t(k));
  if (const char* given = std::getenv("TEXGRID_KIDNAPPED_SEEDS")) {
    list.clear();
    for (const char* p = given; *p != '\0';) {
      char* end = nullptr;
      list.push_back(std::strtoull(p, &end, 10));
      p = *end == ',' ? end + 1 : end + std::strlen(end);
    }
  }
  std::vector<std::string> steps;
  for (const std::uint64_t seed : list) {
    std::size_t updates = 0;
    const auto at = kidnapped(*hallway, seed, updates);
    fmt::print("hallway kidnapped, 1000 particles, seed {}: converged at update {} of {}\n", seed, fmt_step(at), updates);
    std::fflush(stdout);
    steps.push_back(fmt::format("{}:{}", seed, fmt_step(at)));
  }
  fmt::print("hallway kidnapped convergence update per seed: {}\n", fmt::join(steps, " "));
}

/// Wall seconds since t0 and the process's CPU seconds (all threads).
void print_total(Clock::time_point t0) {
  fmt::print("\ntotal {:.0f} s wall, {:.0f} s CPU\n", std::chrono::duration<double>(Clock::now() - t0).count(),
             double(std::clock()) / CLOCKS_PER_SEC);
}

}  // namespace

int main(int argc, char** argv) {
  double step = 0.3;
  int seeds = 6;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--step") == 0) step = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--seeds") == 0) seeds = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--sim-seed") == 0) g_sim_seed = std::uint64_t(std::max(1, std::atoi(argv[i + 1])));
  }
  const auto t0 = Clock::now();
  if (std::getenv("TEXGRID_FITTED_MOTION") != nullptr) {
    auto fit = test::fitted_motion({kWorlds + "lab.yaml", kWorlds + "hallway.yaml"}, {1, 2, 3});
    if (!fit) {
      fmt::print(stderr, "motion fit: {}\n", fit.error().message);
      return 1;
    }
    g_motion = *fit;
    fmt::print("motion spreads fitted on lab + hallway, simulator seeds 1-3: sigma_dd {:.4f} dt {:.4f} cd {:.4f} ct "
               "{:.4f} td {:.4f} tt {:.4f}\n",
               g_motion.sigma_dd, g_motion.sigma_dt, g_motion.sigma_cd, g_motion.sigma_ct, g_motion.sigma_td,
               g_motion.sigma_tt);
  }
  if (const char* k = std::getenv("TEXGRID_KIDNAPPED_ONLY")) {
    kidnapped_seeds(step, std::max(1, std::atoi(k)));
    print_total(t0);
    return 0;
  }
  fmt::print("camera paper benchmark: scanner step {} deg, simulator seed {}, sigma^2 {}, t1 {}, t2 {}\n", step, g_sim_seed,
             std::getenv("TEXGRID_CONSTANT_SIGMA2") != nullptr
                 ? fmt::format("{} (constant)", localize::CameraScoreConfig{}.sigma2)
                 : fmt::format("the run's median of per-update sigma^2 for N_eff = {} N",
                               localize::CameraScoreConfig{}.target_ess_fraction),
             localize::CameraScoreConfig{}.missing_texture_t1, localize::CameraScoreConfig{}.delayed_t2);
  if (std::getenv("TEXGRID_HALLWAY_ONLY") == nullptr) {
    const auto lab = prepare("lab.yaml", step);
    sigma2_from_data(*lab);
    if (std::getenv("TEXGRID_SIGMA2_ONLY") != nullptr) return 0;
    lab_table(*lab, seeds);
    if (std::getenv("TEXGRID_LAB_ONLY") != nullptr) {
      print_total(t0);
      return 0;
    }
  }
  fmt::print("\nHallway (paper: Figs. 1, 4, 5)\n");
  {
    const auto hallway = prepare("hallway.yaml", step);
    hallway_rows(*hallway, "hallway", "11", "0.25 mean, 0.74 max (Fig. 4)");
  }
  {
    const auto changed = prepare("hallway.yaml", step, "hallway_changed.yaml");
    hallway_rows(*changed, "new hallway", "27", "0.59 mean, 1.47 max (Fig. 5)");
  }
  print_total(t0);
  return 0;
}
