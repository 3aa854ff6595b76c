// Rays per second of render::TriangleScene on the lab world: camera-like coherent rays (the robot
// camera along the waypoint loop) and incoherent scanner rays, on all cores and on one core
// (tbb::task_arena), plus full camera renders with shading. Prints a table with the core count.
#include <fmt/format.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>

#include "render/camera.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace {

using namespace texgrid;

/// Runs `work` (which casts `rays_per_call` rays) until at least `min_seconds` passed; rays/s.
double rays_per_second(const std::function<void()>& work, std::size_t rays_per_call, double min_seconds = 1.0) {
  work();  // warm-up
  const auto start = std::chrono::steady_clock::now();
  std::size_t calls = 0;
  double secs = 0.0;
  do {
    work();
    ++calls;
    secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (secs < min_seconds);
  return double(calls * rays_per_call) / secs;
}

std::vector<render::Ray> camera_batch(const std::vector<formats::Pose2>& poses, const formats::CameraConfig& cam) {
  std::vector<render::Ray> rays;
  for (const auto& p : poses) {
    const auto r = render::camera_rays(cam, formats::to_pose3(p) * cam.T_base_camera());
    rays.insert(rays.end(), r.begin(), r.end());
  }
  return rays;
}

std::vector<render::Ray> scanner_batch(const Eigen::Vector3f& origin, int n) {
  std::vector<render::Ray> rays;
  std::uint64_t h = 12345;
  for (int i = 0; i < n; ++i) {  // random directions: incoherent
    h = h * 6364136223846793005ull + 1442695040888963407ull;
    const float az = float(h >> 40) / float(1 << 24) * 6.2831853f;
    const float el = (float((h >> 16) & 0xFFFFFF) / float(1 << 24) - 0.5f) * 1.4f;
    rays.push_back({origin, Eigen::Vector3f(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el))});
  }
  return rays;
}

}  // namespace

int main() {
  auto world = sim::load_world(std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml");
  if (!world) {
    std::fprintf(stderr, "%s\n", world.error().message.c_str());
    return 2;
  }
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  if (!scene) return 3;
  const auto path = sim::waypoint_path(world->waypoints, sim::RobotConfig{});
  std::vector<formats::Pose2> poses;
  for (std::size_t i = 0; i < path.size(); i += path.size() / 8) poses.push_back(path[i]);
  formats::CameraConfig cam;  // 320 x 240, 48 deg
  const auto coherent = camera_batch(poses, cam);
  const auto incoherent = scanner_batch(Eigen::Vector3f(6.0f, 7.0f, 1.5f), int(coherent.size()));
  std::vector<render::Hit> hits(coherent.size());
  const int cores = tbb::info::default_concurrency();

  fmt::print("ray caster benchmark: lab world, {} triangles, {} hardware threads ({} TBB)\n",
             scene->mesh().num_triangles(), std::thread::hardware_concurrency(), cores);
  fmt::print("{:<44} {:>8} {:>14} {:>10}\n", "case", "threads", "Mrays/s", "ratio");
  auto row = [&](const char* name, const std::vector<render::Ray>& rays, render::CastOptions opts) {
    auto work = [&] { scene->cast(rays, hits, opts); };
    double one = 0.0;
    tbb::task_arena single(1);
    single.execute([&] { one = rays_per_second(work, rays.size()); });
    const double all = rays_per_second(work, rays.size());
    fmt::print("{:<44} {:>8} {:>14.2f} {:>10}\n", name, 1, one / 1e6, "1.00");
    fmt::print("{:<44} {:>8} {:>14.2f} {:>10.2f}\n", name, cores, all / 1e6, all / one);
  };
  row("camera rays 320x240 x 8 poses (coherent)", coherent, {.pass_transparent = true, .coherent = true});
  row("scanner rays, random directions", incoherent, {.pass_transparent = true, .coherent = false});
  const double images = rays_per_second(
      [&] { render::render_image(*scene, world->lighting, cam, formats::to_pose3(poses[1]) * cam.T_base_camera()); },
      1);
  fmt::print("{:<44} {:>8} {:>14.2f}   ({:.0f} images/s)\n", "render_image 320x240 incl. shading", cores,
             images * cam.width * cam.height / 1e6, images);
  return 0;
}
