// The camera score's landscape around the true poses of the simulated lab: for every
// robot frame, l^2 over a grid of XY offsets (yaw true) and over yaw offsets (XY true); where the
// minimum lies tells whether the model is biased and by what (camera_landscape.cpp). Variants side
// by side:
//   model      the sensor model as the filter uses it (CameraSensorModel::weigh_camera_poses; a
//              lone pose over t1 missing texture is a delayed set and scores 1e9)
//   point      the voxel render at scoring size, one ray per pixel centre (no area average)
//   mesh-point the world's own mesh, shaded as the simulator does, one ray per pixel centre
//   mesh-area  the world's mesh at camera size, area-averaged like the camera image
//   masked     l^2 over the voxel render's textured pixels only, no inpainting
// Then the scene variants d<lone depth>/<two-layer depth>[s: patchworks][v: vertical faces too]
// (camera_scene_variants.hpp).
// Run by hand: build-*/experiments/camera_landscape_bench [--frames N] [--first K] [--step DEG] [--stations N]
//   [--world FILE] (robot frames simulated, default 40, 0: the whole loop; frames before K not
//   scored, default 0; the scanner's step, default 0.6 deg; map stations, default 0: all of the
//   lab's 9; the world in sample_data/worlds/, default lab.yaml). Switches:
//   TEXGRID_LANDSCAPE_WORLD_SEED=K: the simulated map, odometry and images drawn with seed K (default 1);
//   TEXGRID_LANDSCAPE_MESH=1: the two mesh variants; TEXGRID_LANDSCAPE_DEPTH=1: the floor's and
//   ceiling's voxel layers, and surface offsets too; TEXGRID_LANDSCAPE_BANDS=1: per frame, l^2 by
//   8-row band at the truth and at the best forward offset; TEXGRID_LANDSCAPE_DUMP=DIR: per-frame
//   images (camera | mesh | render | inpainted, 64x48 x5); TEXGRID_LANDSCAPE_VERBOSE=1: per-frame
//   minima (with TRACK: per seed, the error after every update).
//   TEXGRID_LANDSCAPE_CLASSES=1: instead, per map variant, the missing pixels at the true poses.
//   TEXGRID_LANDSCAPE_TRACK=SEEDS: instead, the filter (50 particles, SEEDS runs) per scene
//   variant (camera_track.cpp); with it TEXGRID_LANDSCAPE_ONLY=K: map variant K only (9: none);
//   TEXGRID_LANDSCAPE_FIRST_SEED=K: filter seeds K.. (default 1); TEXGRID_LANDSCAPE_SIGMA2=S: the
//   score's sigma^2; TEXGRID_LANDSCAPE_GAPS=mask: the score over textured pixels only (GapScoring);
//   TEXGRID_LANDSCAPE_MESH=1: the filter on the world's mesh rendered instead of
//   the map too (=point or =area for one of them); TEXGRID_LANDSCAPE_HYBRID=1: per map variant
//   also the mesh with the map's gaps inpainted, and the map's textured pixels with the mesh's in
//   its gaps, and the map's colors on the mesh's geometry (=gaps, =map, =colors for one of them).
#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <string>

#include "experiments/camera_landscape.hpp"
#include "experiments/camera_scene_variants.hpp"
#include "experiments/camera_track.hpp"
#include "testing/data_paths.hpp"

namespace {

using namespace texgrid;

/// The command line's and the environment's switches (the list above).
struct Switches {
  int frames = 40;
  double step = 0.6;                        ///< [deg]
  std::size_t stations = 0;                 ///< 0: all of the lab's 9
  std::uint64_t world_seed = 1;
  std::string world = "lab.yaml";           ///< in sample_data/worlds/
  bool classes = false;
  std::optional<bench::TrackOptions> track;  ///< the filter instead of the landscape
  bench::LandscapeOptions landscape;
};

std::optional<std::string> env_string(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::optional<std::string>(value) : std::nullopt;
}

bool env_set(const char* name) { return std::getenv(name) != nullptr; }

bench::TrackOptions track_options(const char* seeds, bool verbose) {
  bench::TrackOptions t;
  t.seeds = std::atoi(seeds);
  if (const char* first = std::getenv("TEXGRID_LANDSCAPE_FIRST_SEED")) t.first_seed = std::atoi(first);  // validation seeds
  t.verbose = verbose;
  if (const char* only = std::getenv("TEXGRID_LANDSCAPE_ONLY")) t.only = std::size_t(std::atoi(only));
  if (const char* sigma2 = std::getenv("TEXGRID_LANDSCAPE_SIGMA2")) t.sigma2 = std::atof(sigma2);
  t.masked_gaps = env_string("TEXGRID_LANDSCAPE_GAPS") == "mask";
  t.mesh = env_string("TEXGRID_LANDSCAPE_MESH");
  t.hybrid = env_string("TEXGRID_LANDSCAPE_HYBRID");
  return t;
}

Switches read_switches(int argc, char** argv) {
  Switches s;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--frames") == 0) s.frames = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--step") == 0) s.step = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--stations") == 0) s.stations = std::size_t(std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--world") == 0) s.world = argv[i + 1];
    if (std::strcmp(argv[i], "--first") == 0) s.landscape.first_frame = std::size_t(std::atoi(argv[i + 1]));
  }
  if (const char* seed = std::getenv("TEXGRID_LANDSCAPE_WORLD_SEED")) s.world_seed = std::uint64_t(std::atoll(seed));
  s.classes = env_set("TEXGRID_LANDSCAPE_CLASSES");
  bench::LandscapeOptions& l = s.landscape;
  l.scanner_step_deg = s.step;
  l.mesh = env_set("TEXGRID_LANDSCAPE_MESH");
  l.depth = env_set("TEXGRID_LANDSCAPE_DEPTH");
  l.bands = env_set("TEXGRID_LANDSCAPE_BANDS");
  l.verbose = env_set("TEXGRID_LANDSCAPE_VERBOSE");
  l.dump_dir = env_string("TEXGRID_LANDSCAPE_DUMP");
  if (const char* seeds = std::getenv("TEXGRID_LANDSCAPE_TRACK")) s.track = track_options(seeds, l.verbose);
  return s;
}

/// The floor's and ceiling's voxel layers: occupied voxels per layer.
void print_floor_layers(const pipeline::FrozenGrid& grid) {
  std::map<int, std::size_t> layers;
  for (const auto& v : grid.occupied())
    if (v.key.z <= 1 || v.key.z >= 48) ++layers[v.key.z];
  for (const auto& [z, n] : layers) fmt::print("occupied voxels in layer z = {}: {}\n", z, n);
}

/// Per map variant: the missing pixels at the true poses.
void print_classes(const test::CameraSimWorld& w, const localize::CameraSensorModel& model) {
  const auto camera = *w.run.log.camera;
  const auto pinhole = model.scoring_camera(camera);
  for (const bench::SceneVariant& variant : bench::scene_variants()) {
    const auto scene = bench::build_scene(w.grid, variant);
    double texture = 0, occupancy = 0;
    int frames_n = 0, over_t1 = 0;
    for (const auto& image : w.run.log.images) {
      const auto truth = localize::pose_at(w.run.log.groundtruth, image.t, 0.05);
      if (!truth) continue;
      const auto s = localize::classify(render::render_voxels(scene, pinhole, model.camera_pose(*truth, camera), 30.0f),
                                        model.config().score);
      texture += s.missing_texture, occupancy += s.missing_occupancy, ++frames_n;
      over_t1 += s.missing_texture > model.config().score.missing_texture_t1 ? 1 : 0;
    }
    fmt::print("{:>11}: at {} true poses: missing texture {:.2f}%, missing occupancy {:.2f}%, {} over t1\n",
               bench::variant_name(variant), frames_n, 100 * texture / frames_n, 100 * occupancy / frames_n, over_t1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Switches s = read_switches(argc, argv);
  const std::string world_file = texgrid::testing::sample_data("worlds").string() + "/" + s.world;
  auto w = test::simulate_camera_world(world_file, {.angular_step_deg = s.step, .max_stations = s.stations,
                                                    .max_frames = s.frames, .seed = s.world_seed});
  if (!w) return fmt::print(stderr, "{}\n", w.error().message), 1;
  if (s.landscape.depth) print_floor_layers(w->grid);
  const auto world = sim::load_world(world_file);
  if (!world) return fmt::print(stderr, "{}\n", world.error().message), 1;
  const auto mesh = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  if (!mesh) return fmt::print(stderr, "{}\n", mesh.error().message), 1;
  const localize::CameraSensorModel model(render::VoxelScene::build(localize::scene_input(w->grid)).value(),
                                          test::in_memory_images(w->run));
  if (s.classes) {
    print_classes(*w, model);
  } else if (s.track) {
    bench::track_scenes(*w, *mesh, world->lighting, *s.track);
  } else {
    bench::print_landscape(*w, *mesh, world->lighting, model, s.landscape);
  }
  return 0;
}
