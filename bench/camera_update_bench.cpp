// Camera sensor-model throughput: one sensor update = render every particle's view of a
// textured voxel room at 64x48 (Embree, TBB over particles), inpaint what is missing, normalize
// and compare with the camera image. Prints rays/s, updates/s for 100 and 1,000 particles against
// the goals (30/s and 3/s on 2 cores) and the share of time in rendering, inpainting and scoring;
// then the same on the simulated lab's map as the sensor sees it (every station at 0.6 deg, the
// robot's first image, particles around its true pose), with both gap scorings.
// Run by hand: build-*/bench/camera_update_bench [repeats] (TEXGRID_LAB_ONLY=1: the lab rows only)
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <ctime>
#include <cstdlib>
#include <random>
#include <thread>
#include <vector>

#include "localize/camera/camera_sensor_model.hpp"
#include "testing/camera_sim.hpp"

namespace {

using namespace texgrid;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A 6 x 5 x 2.5 m room at 5 cm with four boxes (tables, cupboards), random colors, 0.5 % of the
/// voxels never observed (missing texture) and a doorway onto unknown space.
render::VoxelSceneInput bench_room() {
  render::VoxelSceneInput in;
  in.resolution = 0.05;
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> color(20, 235);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto in_box = [](int x, int y, int z) {
    return (z < 15 && x >= 20 && x < 44 && y >= 30 && y < 46) || (z < 36 && x >= 90 && x < 118 && y >= 4 && y < 20) ||
           (z < 18 && x >= 60 && x < 76 && y >= 70 && y < 96) || (z < 28 && x >= 6 && x < 18 && y >= 80 && y < 96);
  };
  for (int z = 0; z < 50; ++z)
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 120; ++x) {
        if (x == 119 && y >= 40 && y < 58 && z >= 1 && z < 42) continue;  // doorway: unknown beyond
        if (x == 0 || x == 119 || y == 0 || y == 99 || z == 0 || z == 49 || in_box(x, y, z)) {
          render::SceneVoxel v;
          v.key = {x, y, z};
          v.rgb = {std::uint8_t(color(rng)), std::uint8_t(color(rng)), std::uint8_t(color(rng))};
          v.has_color = true;
          v.face_mask = u(rng) < 0.005 ? 0 : 0x3f;
          in.occupied.push_back(v);
        } else {
          in.free.push_back({x, y, z});
        }
      }
  return in;
}

/// n camera poses drawn uniformly inside the bench room (seed 5: every run weighs the same poses).
std::vector<formats::Pose3> room_poses(const localize::CameraSensorModel& model, const formats::CameraConfig& camera,
                                       std::size_t n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0.4, 5.6), uy(0.4, 4.6), uyaw(-M_PI, M_PI);
  std::vector<formats::Pose3> poses(n);
  for (auto& p : poses) p = model.camera_pose({ux(rng), uy(rng), uyaw(rng)}, camera);
  return poses;
}

/// The goal: 30 updates per second with 100 particles, 3 with 1,000.
double goal_updates_per_s(std::size_t particles) { return particles <= 100 ? 30.0 : 3.0; }

/// Updates on the simulated lab's map: n particles within 0.3 m / 0.1 rad of the robot's first
/// true pose, weighed against its first camera image, inpainted and masked.
void lab_rows(int repeats) {
  const auto t0 = Clock::now();
  auto w = test::simulate_camera_world(std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml",
                                       {.angular_step_deg = 0.6, .max_frames = 2, .seed = 11});
  if (!w) return fmt::print(stderr, "lab: {}\n", w.error().message);
  const auto& log = w->run.log;
  const auto truth = localize::pose_at(log.groundtruth, log.images.front().t, 0.05);
  if (!truth || w->run.images.empty()) return fmt::print(stderr, "lab: no first frame\n");
  fmt::print("\nlab map (simulated, 0.6 deg scanner step, every station): {} occupied voxels, prepared in {:.0f} s\n",
             w->grid.occupied().size(), seconds_since(t0));
  for (const auto gaps : {localize::GapScoring::kInpaint, localize::GapScoring::kMask}) {
    localize::CameraModelConfig config;
    config.score.gaps = gaps;
    const localize::CameraSensorModel model(render::VoxelScene::build(localize::scene_input(w->grid)).value(), config);
    const auto camera = log.camera.value_or(formats::CameraConfig{});
    const auto pinhole = model.scoring_camera(camera);
    const cv::Mat z = localize::scoring_image(w->run.images.front(), config.score);
    for (const std::size_t n : {std::size_t(100), std::size_t(1000)}) {
      std::mt19937_64 rng(5);
      std::uniform_real_distribution<double> d(-0.3, 0.3), dyaw(-0.1, 0.1);
      std::vector<formats::Pose3> poses(n);
      for (auto& p : poses) p = model.camera_pose({truth->x + d(rng), truth->y + d(rng), truth->yaw + dyaw(rng)}, camera);
      std::vector<double> out(n);
      const auto start = Clock::now();
      const std::clock_t cpu_start = std::clock();
      for (int r = 0; r < repeats; ++r) model.weigh_camera_poses(z, pinhole, poses, out);
      const double per_update = seconds_since(start) / repeats;
      const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC / repeats;
      fmt::print("lab, {:<7} gaps, {:>4} particles: {:.1f} ms per update, {:.1f} updates/s (goal {:.0f}, ratio {:.2f}), "
                 "{:.1f} CPU ms per update\n",
                 localize::gap_scoring_name(gaps), n, 1e3 * per_update, 1.0 / per_update, goal_updates_per_s(n),
                 (1.0 / per_update) / goal_updates_per_s(n), 1e3 * cpu);
    }
  }
}

struct Timing {
  double render = 0, inpaint = 0, score = 0, update = 0;
  double update_cpu = 0;  ///< process CPU seconds (all threads): meaningful on a loaded machine
};

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  if (std::getenv("TEXGRID_LAB_ONLY") != nullptr) return lab_rows(repeats), 0;
  const auto t_build = Clock::now();
  auto scene = render::VoxelScene::build(bench_room());
  if (!scene) return fmt::print(stderr, "{}\n", scene.error().message), 1;
  const auto stats = scene->stats();
  const double build_s = seconds_since(t_build);
  localize::CameraModelConfig config;
  const localize::CameraSensorModel model(std::move(scene).value(), config);
  formats::CameraConfig camera;  // 320x240, 48 deg, 0.19 m high
  const render::Pinhole pinhole = model.scoring_camera(camera);
  fmt::print("camera update benchmark: voxel room 6 x 5 x 2.5 m at 5 cm, {} exposed faces -> {} merged quads "
             "(+{} free|unknown faces), scene built in {:.2f} s; {} hardware threads; scoring {}x{}\n",
             stats.exposed_faces, stats.quads, stats.boundary_faces, build_s, std::thread::hardware_concurrency(),
             pinhole.width, pinhole.height);
  // The "camera image": the map rendered at 320x240 from inside the room, downsampled.
  const auto T0 = model.camera_pose({3.0, 2.5, 0.4}, camera);
  const cv::Mat z = localize::scoring_image(model.render_view(T0, render::Pinhole::from_camera(camera)).color, config.score);
  fmt::print("{:>9} | {:>10} | {:>10} | {:>9} | {:>5} | {:>7} | {:>7} | {:>7} | {:>7} | {:>10} | {:>12}\n", "particles",
             "update ms", "updates/s", "goal /s", "ratio", "Mrays/s", "render", "inpaint", "score", "cpu ms/upd",
             "2-core est/s");
  for (const std::size_t n : {std::size_t(100), std::size_t(1000)}) {
    const auto poses = room_poses(model, camera, n);
    Timing t;
    std::vector<double> out(n);
    std::size_t delayed = 0;
    for (int r = 0; r < repeats; ++r) {
      // The update as the filter runs it.
      auto start = Clock::now();
      const std::clock_t cpu_start = std::clock();
      delayed += model.weigh_camera_poses(z, pinhole, poses, out).batch.skip_resampling ? 1 : 0;
      t.update += seconds_since(start);
      t.update_cpu += double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
      // The same phases one at a time, for their shares.
      std::vector<render::VoxelView> views(n);
      std::vector<cv::Mat> filled(n);
      start = Clock::now();
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { views[i] = model.render_view(poses[i], pinhole); });
      t.render += seconds_since(start);
      start = Clock::now();
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { filled[i] = localize::inpainted(views[i], config.score); });
      t.inpaint += seconds_since(start);
      start = Clock::now();
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        out[i] = localize::squared_l2(localize::normalize_channels(filled[i]), z);
      });
      t.score += seconds_since(start);
    }
    const double per_update = t.update / repeats, parts = t.render + t.inpaint + t.score;
    const double goal = goal_updates_per_s(n);
    const double rays = double(n) * pinhole.width * pinhole.height;
    const double cpu = t.update_cpu / repeats;
    fmt::print("{:>9} | {:>10.1f} | {:>10.1f} | {:>9.0f} | {:>5.2f} | {:>7.2f} | {:>6.0f}% | {:>6.0f}% | {:>6.0f}% | {:>10.1f} | {:>12.1f}{}\n",
               n, 1e3 * per_update, 1.0 / per_update, goal, (1.0 / per_update) / goal, rays * repeats / t.render / 1e6,
               100 * t.render / parts, 100 * t.inpaint / parts, 100 * t.score / parts, 1e3 * cpu, 2.0 / cpu,
               delayed > 0 ? fmt::format("  ({} of {} updates delayed)", delayed, repeats) : "");
  }
  fmt::print("ratio = measured updates/s / goal; Mrays/s from the render phase alone (wall clock); "
             "2-core est = 2 / CPU seconds per update (an idle 2-core machine, perfect scaling).\n");
  // The same updates scored over the textured pixels only (--camera-gaps mask): no inpainting.
  localize::CameraModelConfig masked_config = config;
  masked_config.score.gaps = localize::GapScoring::kMask;
  const localize::CameraSensorModel masked(render::VoxelScene::build(bench_room()).value(), masked_config);
  for (const std::size_t n : {std::size_t(100), std::size_t(1000)}) {
    const auto poses = room_poses(masked, camera, n);
    std::vector<double> out(n);
    const auto start = Clock::now();
    for (int r = 0; r < repeats; ++r) masked.weigh_camera_poses(z, pinhole, poses, out);
    const double per_update = seconds_since(start) / repeats, goal = goal_updates_per_s(n);
    fmt::print("masked gaps, {:>4} particles: {:.1f} ms per update, {:.1f} updates/s, ratio {:.2f}\n", n,
               1e3 * per_update, 1.0 / per_update, (1.0 / per_update) / goal);
  }
  lab_rows(repeats);
  return 0;
}
