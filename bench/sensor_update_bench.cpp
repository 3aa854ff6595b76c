// Time per sensor update (the weighting of every particle) for each laser model, 1,000 and 10,000
// particles x 60 beams, on 1 and 2 threads. Goal: likelihood field, 10,000 x 60, < 5 ms
// on 2 cores. On a loaded machine read the 1-thread CPU time: the work, which 2 idle cores halve.
// The peer figure is ROS amcl's default load (5,000 particles x 30 beams at most), printed as the
// ratio of our 10,000 x 60 work to it; the map is the tests' synthetic building, or a real CARMEN
// building when ../shared/data is present.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "formats/robot_log.hpp"
#include "localize/core/particle_filter.hpp"
#include "localize/laser/laser_models.hpp"
#include "localize/laser/log_map.hpp"
#include "testing/data_paths.hpp"
#include "testing/localize_fixtures.hpp"

namespace texgrid::localize {
namespace {

struct Scene {
  formats::Grid2D map;
  formats::LaserScan scan;
  std::vector<formats::Pose2> poses;  ///< 10,000 around the scan pose (a tracking-sized cloud) and across the map
};

Scene make_scene(bool real) {
  Scene s;
  const auto log_path = texgrid::testing::real_data("carmen_corrected/aces-corrected.log.gz");
  if (real && std::filesystem::exists(log_path)) {
    auto log = formats::read_robot_log(log_path);
    LogMapConfig c;
    c.max_range = 20.0;
    if (log && map_from_log(*log, c)) {
      s.map = *map_from_log(*log, c);
      s.scan = log->scans[log->scans.size() / 2];
      s.scan.max_range = 20.0;
    }
  }
  if (s.map.cells.empty()) {
    s.map = fixtures::make_world();
    std::mt19937_64 rng(1);
    s.scan = fixtures::simulate_scan(s.map, {3.0, 3.5, 0.3}, 0.0, rng);
  }
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  const FreeSpace free(s.map);
  for (int i = 0; i < 10000; ++i) {
    const auto& c = s.scan.robot_pose;
    s.poses.push_back(i % 2 == 0 ? formats::Pose2{c.x + 0.3 * g(rng), c.y + 0.3 * g(rng), c.yaw + 0.2 * g(rng)}
                                 : free.sample(rng));
  }
  return s;
}

const Scene& scene(bool real) {
  static const Scene synthetic = make_scene(false), building = make_scene(true);
  return real ? building : synthetic;
}

template <class Model>
void BM_SensorUpdate(benchmark::State& state) {
  const bool real = state.range(1) != 0;
  const auto& s = scene(real);
  LaserModelConfig config;
  config.beams = 60;
  if (real) config.max_range = 20.0;
  const Model model(s.map, config);
  const std::size_t n = std::size_t(state.range(0));
  const std::span<const formats::Pose2> poses(s.poses.data(), n);
  std::vector<double> out(n);
  const Observation z{0.0, &s.scan, nullptr, nullptr};
  for (auto _ : state) {
    weigh_particles(model, z, poses, out, int(state.range(2)));
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["beams"] = double(std::min<std::size_t>(60, s.scan.ranges.size()));
  state.counters["particles"] = double(n);
  // Work relative to ROS amcl's default maximum load (5,000 particles x 30 beams).
  state.counters["x_amcl_default_load"] = double(n) * 60.0 / (5000.0 * 30.0);
}

BENCHMARK_TEMPLATE(BM_SensorUpdate, LikelihoodFieldModel)->ArgsProduct({{1000, 10000}, {0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->ArgNames({"n", "real", "threads"});
BENCHMARK_TEMPLATE(BM_SensorUpdate, BeamModel)->ArgsProduct({{1000, 10000}, {0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->ArgNames({"n", "real", "threads"});
BENCHMARK_TEMPLATE(BM_SensorUpdate, PropagationModel)->ArgsProduct({{1000, 10000}, {0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->ArgNames({"n", "real", "threads"});

}  // namespace
}  // namespace texgrid::localize

BENCHMARK_MAIN();
