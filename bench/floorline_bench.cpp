// Images per second through the floorline steps 1-5 at 320x240 and 640x480, with each
// step alone beside the whole, on a synthetic floor/wall image with sensor noise.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include "localize/floorline/floorline.hpp"
#include "testing/floorline_test_images.hpp"

namespace {

using texgrid::localize::FloorlineConfig;

cv::Mat bench_image(int width, int height, texgrid::formats::CameraConfig& cam) {
  cam = texgrid::formats::CameraConfig{}.resized(width, height);
  cam.pitch_deg = 8.0;
  cv::Mat image = texgrid::test::render_wall_image(cam, 2.5);
  texgrid::test::add_noise(image, 3.0, 1);
  return image;
}

// Args: width, height, OpenCV threads (0: sequential; -1: OpenCV's default pool).
void BM_FloorlineSteps1to5(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(2)));
  texgrid::formats::CameraConfig cam;
  const cv::Mat image = bench_image(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), cam);
  std::size_t readings = 0;
  for (auto _ : state) {
    auto result = texgrid::localize::extract_floorline(image, cam);
    readings = result.scan.size();
    benchmark::DoNotOptimize(result);
  }
  state.SetItemsProcessed(state.iterations());  // items/s = images per second
  state.counters["readings"] = static_cast<double>(readings);
  state.SetLabel(state.range(2) == 0 ? "sequential" : "OpenCV threads");
  cv::setNumThreads(-1);
}
BENCHMARK(BM_FloorlineSteps1to5)
    ->ArgsProduct({{320}, {240}, {0, -1}})
    ->ArgsProduct({{640}, {480}, {0, -1}})
    ->Unit(benchmark::kMillisecond);

// One step at a time (inputs precomputed, sequential), to see where the time goes.
void BM_FloorlineStep(benchmark::State& state) {
  cv::setNumThreads(0);
  texgrid::formats::CameraConfig cam;
  const cv::Mat image = bench_image(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), cam);
  const FloorlineConfig config;
  const auto full = texgrid::localize::extract_floorline(image, cam, config);
  const int step = static_cast<int>(state.range(2));
  for (auto _ : state) {
    switch (step) {
      case 1: {
        texgrid::localize::FloorlineImages im;
        texgrid::localize::split_hsv(image, config.full_range_hue, im);
        benchmark::DoNotOptimize(im);
        break;
      }
      case 2: benchmark::DoNotOptimize(texgrid::localize::detect_edges(full.images.subtracted, config)); break;
      case 3: {
        const cv::Mat opened = texgrid::localize::remove_small_components(full.images.edges, config.min_component_px);
        benchmark::DoNotOptimize(texgrid::localize::dilate_disk(opened, config.dilate_radius_px));
        break;
      }
      case 4:
        benchmark::DoNotOptimize(texgrid::localize::cast_rays(full.images.dilated, &full.images.opened,
                                                              full.ray_origin, config.num_rays, config.ray_fan_deg));
        break;
      default: benchmark::DoNotOptimize(texgrid::localize::rays_to_scan(full.rays, cam, config)); break;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("step " + std::to_string(step));
  cv::setNumThreads(-1);
}
BENCHMARK(BM_FloorlineStep)
    ->ArgsProduct({{320}, {240}, {1, 2, 3, 4, 5}})
    ->ArgsProduct({{640}, {480}, {1, 2, 3, 4, 5}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
