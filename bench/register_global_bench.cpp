// Pairs registered without an initial guess: texgrid (FPFH, max clique + GNC-TLS, GICP) beside
// Open3D's global registration (bench/open3d_global.py: FPFH, RANSAC, point-to-plane ICP) on the
// same preprocessed clouds at the same feature voxel, in one run. Success: within 10 cm / 5 deg of
// the reference. Pairs: PCL's room scans (reference: texgrid's GICP from the tutorial's guess), the
// simulated lab (small preset, truth), the synthetic room from six yaws (truth), 7-Scenes
// redkitchen frames 30 apart (published poses) and MRPT's Kinect views (published, approximate).
// Timed per pair from the preprocessed clouds: levels, features, estimate, refinement.
// `register_global_bench lab small|demo|full`: the whole simulated lab from identity instead.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "formats/cloud_io.hpp"
#include "formats/rgbd_frames.hpp"
#include "formats/cloud_ops.hpp"
#include "pipeline/register/color_agreement.hpp"
#include "pipeline/register/global/global_align.hpp"
#include "pipeline/register/global/unposed_registration.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "testing/data_paths.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/register_lab.hpp"

namespace {
namespace fs = std::filesystem;
using namespace texgrid;
using formats::Pose3;

constexpr double kDeg = M_PI / 180.0;

struct Pair {
  std::string name;
  formats::ColorCloud target, source;  ///< preprocessed, scanner frames
  Pose3 reference = Pose3::Identity();  ///< T_target_source
  pipeline::PairConfig pair;
  double preprocess_voxel_m = 0.05;
};

struct Outcome {
  Pose3 T = Pose3::Identity();
  double seconds = 0.0, cpu_seconds = 0.0;
};

bool success(const Pose3& reference, const Pose3& T) {
  const auto e = test::pose_error(reference, T);
  return e.translation_m <= 0.10 && e.rotation_rad <= 5.0 * kDeg;
}

formats::ColorCloud preprocessed(const formats::ColorCloud& cloud, double voxel_m) {
  pipeline::PreprocessConfig pre;
  pre.voxel_m = voxel_m;
  pre.normal_neighbors = 0;
  auto r = pipeline::preprocess_scan(cloud, pre, "bench");
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(r).value();
}

double pair_voxel(const Pair& p) {
  const pipeline::global::GlobalPairConfig config;
  return std::max({p.preprocess_voxel_m, pipeline::global::feature_voxel(p.target, config.target_points),
                   pipeline::global::feature_voxel(p.source, config.target_points)});
}

Outcome run_texgrid(const Pair& p) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  const pipeline::global::GlobalPairConfig config;
  const double voxel = pair_voxel(p);
  const auto t = pipeline::prepare_cloud(p.target, p.pair), s = pipeline::prepare_cloud(p.source, p.pair);
  const auto ft = pipeline::global::scan_features(p.target, voxel, config);
  const auto fs = pipeline::global::scan_features(p.source, voxel, config);
  const auto r = pipeline::global::register_pair_without_guess(t, s, ft, fs, config, p.pair);
  Outcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  out.T = r.refined.T_target_source;  // judged against the reference whatever the pair's own verdict
  return out;
}

std::vector<Pair> make_pairs() {
  std::vector<Pair> pairs;
  const fs::path real = texgrid::testing::real_data();
  const auto read = [](const fs::path& path) {
    auto r = formats::read_cloud(path);
    if (!r) throw std::runtime_error(r.error().message);
    return r->cloud;
  };
  if (fs::exists(real / "pcl_room_scans")) {
    Pair p{"room", preprocessed(read(real / "pcl_room_scans/room_scan1.pcd"), 0.05),
           preprocessed(read(real / "pcl_room_scans/room_scan2.pcd"), 0.05), Pose3::Identity(), {}, 0.05};
    p.reference = pipeline::align_pair(p.target, p.source, test::station(1.79387, 0.720047, 0.0, 0.6931), p.pair).T_target_source;
    pairs.push_back(std::move(p));
  }
  const test::Lab lab = test::simulated_lab("small", {}, 1);
  for (std::size_t i = 0; i < lab.scans.size(); ++i)
    for (std::size_t j = i + 1; j < lab.scans.size(); ++j)
      pairs.push_back({fmt::format("lab_{}_{}", i, j), preprocessed(lab.scans[i].cloud, 0.05),
                       preprocessed(lab.scans[j].cloud, 0.05), lab.truth[i].inverse() * lab.truth[j], {}, 0.05});
  const auto room = test::make_room(0.05F);
  const Pose3 A = test::station(3.0, 3.0, 1.2, 0.0);
  for (int k = 0; k < 6; ++k) {
    const Pose3 B = test::station(6.0, 4.0, 1.0, (30.0 + 60.0 * k) * kDeg);
    pairs.push_back({fmt::format("synthetic_yaw{}", 30 + 60 * k), preprocessed(test::view_from(room, A, 12.0, 0.005, 1), 0.05),
                     preprocessed(test::view_from(room, B, 12.0, 0.005, 2 + k), 0.05), A.inverse() * B, {}, 0.05});
  }
  if (fs::exists(real / "7scenes_redkitchen_second_half")) {
    auto folder = formats::list_rgbd_folder(real / "7scenes_redkitchen_second_half", 3);
    if (!folder) throw std::runtime_error(folder.error().message);
    std::vector<formats::ColorCloud> clouds;
    std::vector<Pose3> poses;
    for (const auto& files : folder->frames) {
      auto frame = formats::read_rgbd_frame(files);
      if (!frame) throw std::runtime_error(frame.error().message);
      auto scan = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
      if (!scan) throw std::runtime_error(scan.error().message);
      clouds.push_back(preprocessed(scan->cloud, 0.05));
      poses.push_back(scan->T_world_camera);
    }
    for (std::size_t k = 0; k + 1 < clouds.size(); ++k)
      pairs.push_back({fmt::format("7scenes_{}", k), clouds[k], clouds[k + 1], poses[k].inverse() * poses[k + 1], {}, 0.05});
  }
  if (fs::exists(real / "mrpt_pbmap_kinect4")) {
    pipeline::PairConfig mrpt;
    mrpt.levels_m = {0.08, 0.04, 0.02};
    mrpt.min_fitness = 0.2;
    std::vector<formats::ColorCloud> clouds;
    std::vector<Pose3> poses;
    for (int k = 0; k < 4; ++k) {
      auto pose = formats::read_pose_matrix(real / "mrpt_pbmap_kinect4" / fmt::format("pose{}.txt", k));
      if (!pose) throw std::runtime_error(pose.error().message);
      poses.push_back(*pose);
      clouds.push_back(preprocessed(read(real / "mrpt_pbmap_kinect4" / fmt::format("pointcloud{}.pcd", k)), 0.02));
    }
    for (int k = 0; k < 3; ++k)
      pairs.push_back({fmt::format("mrpt_{}", k), clouds[k], clouds[k + 1], poses[k].inverse() * poses[k + 1], mrpt, 0.02});
  }
  return pairs;
}

std::map<std::string, Outcome> run_open3d(const std::vector<Pair>& pairs, const fs::path& dir) {
  nlohmann::json spec = {{"seed", 0}, {"pairs", nlohmann::json::array()}};
  for (const auto& p : pairs) {
    const fs::path t = dir / (p.name + "_target.ply"), s = dir / (p.name + "_source.ply");
    if (!formats::write_cloud(t, p.target).ok() || !formats::write_cloud(s, p.source).ok())
      throw std::runtime_error("cannot write " + t.string());
    spec["pairs"].push_back({{"name", p.name}, {"target", t.string()}, {"source", s.string()}, {"voxel", pair_voxel(p)}});
  }
  std::ofstream(dir / "pairs.json") << spec.dump();
  const std::string cmd = fmt::format("/usr/bin/python3 '{}/open3d_global.py' '{}' '{}'", TEXGRID_BENCH_DIR,
                                      (dir / "pairs.json").string(), (dir / "result.json").string());
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("open3d_global.py failed: " + cmd);
  const auto result = nlohmann::json::parse(std::ifstream(dir / "result.json"));
  std::map<std::string, Outcome> out;
  for (const auto& p : pairs) {
    Outcome o;
    o.seconds = result[p.name]["seconds"];
    o.cpu_seconds = result[p.name]["cpu_seconds"];
    const auto& m = result[p.name]["pose"];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) o.T(r, c) = m[r][c];
    out[p.name] = o;
  }
  return out;
}

}  // namespace

/// `register_global_bench lab PRESET`: the simulated lab with every pose unknown (identity),
/// registered as `texgrid register` does without poses; each scan's error against the truth in
/// scan 0's frame, and the wall time of the registration (the simulation not counted).
int run_lab(const std::string& preset) {
  const test::Lab lab = test::simulated_lab(preset, {}, 1);
  auto scans = lab.scans;
  for (auto& s : scans) s.T_world_scanner = Pose3::Identity();
  const auto start = std::chrono::steady_clock::now();
  const auto report = pipeline::global::register_without_poses(
      scans, std::vector<std::optional<Pose3>>(scans.size()), pipeline::RegistrationConfig{}, {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!report) {
    fmt::print("lab {}: FAILED: {}\n", preset, report.error().message);
    return 1;
  }
  const auto& r = report->registration;
  const Pose3 to_truth = lab.truth[r.order.front()] * r.scans[r.order.front()].T_world_scanner.inverse();
  double worst_m = 0.0, worst_rad = 0.0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const auto e = test::pose_error(lab.truth[k], to_truth * r.scans[k].T_world_scanner);
    worst_m = std::max(worst_m, r.scans[k].registered ? e.translation_m : INFINITY);
    worst_rad = std::max(worst_rad, r.scans[k].registered ? e.rotation_rad : INFINITY);
    fmt::print("lab {} {:<8} {} {:.3f} cm / {:.4f} deg\n", preset, r.scans[k].id,
               r.scans[k].registered ? "placed" : "LEFT OUT", 100 * e.translation_m, e.rotation_rad / kDeg);
  }
  if (std::getenv("TEXGRID_COLOR_DIAG")) {  // each candidate pair's color agreement at its refined pose and at the truth
    std::vector<formats::ColorCloud> thin;
    for (const auto& s : scans) thin.push_back(formats::voxel_downsample(s.cloud, 0.05));
    for (const auto& c : report->candidates) {
      const Pose3 truth = lab.truth[c.target].inverse() * lab.truth[c.source];
      const auto e = test::pose_error(truth, c.refined.T_target_source);
      fmt::print("pair {}->{} {} fit {:.3f} err {:.2f} m / {:.1f} deg, color {:.1f} (at the truth {:.1f})\n", c.source,
                 c.target, c.kept ? "kept" : "dropped", c.refined.fitness, e.translation_m, e.rotation_rad / kDeg,
                 pipeline::color_disagreement(thin[c.target], thin[c.source], c.refined.T_target_source, 0.1),
                 pipeline::color_disagreement(thin[c.target], thin[c.source], truth, 0.1));
    }
  }
  fmt::print("lab {}: {} scans from identity, worst {:.3f} cm / {:.4f} deg, {:.1f} s wall, {} hardware threads\n",
             preset, scans.size(), 100 * worst_m, worst_rad / kDeg, seconds, std::thread::hardware_concurrency());
  return 0;
}

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  if (argc == 3 && std::string(argv[1]) == "lab") return run_lab(argv[2]);
  const auto pairs = make_pairs();
  const fs::path dir = fs::temp_directory_path() / fmt::format("texgrid_register_global_bench_{}", ::getpid());
  fs::create_directories(dir);
  std::map<std::string, Outcome> ours;
  for (const auto& p : pairs) ours[p.name] = run_texgrid(p);
  const auto theirs = run_open3d(pairs, dir);
  fs::remove_all(dir);
  fmt::print("{} pairs from no guess; success = within 10 cm / 5 deg of the reference; {} hardware threads\n",
             pairs.size(), std::thread::hardware_concurrency());
  fmt::print("{:<16} {:>8} {:>12} {:>8} {:>8} {:>12} {:>8}\n", "pair", "voxel", "texgrid err", "wall s", "", "open3d err", "wall s");
  int ok_ours = 0, ok_theirs = 0;
  double wall_ours = 0, wall_theirs = 0, cpu_ours = 0, cpu_theirs = 0;
  for (const auto& p : pairs) {
    const auto& a = ours.at(p.name);
    const auto& b = theirs.at(p.name);
    const auto ea = test::pose_error(p.reference, a.T), eb = test::pose_error(p.reference, b.T);
    ok_ours += success(p.reference, a.T);
    ok_theirs += success(p.reference, b.T);
    wall_ours += a.seconds, wall_theirs += b.seconds, cpu_ours += a.cpu_seconds, cpu_theirs += b.cpu_seconds;
    fmt::print("{:<16} {:>8.3f} {:>6.3f}m/{:>4.1f}d {:>8.2f} {:>8} {:>6.3f}m/{:>4.1f}d {:>8.2f}\n", p.name, pair_voxel(p),
               ea.translation_m, ea.rotation_rad / kDeg, a.seconds, success(p.reference, a.T) ? "ok" : "FAIL",
               eb.translation_m, eb.rotation_rad / kDeg, b.seconds);
  }
  fmt::print("texgrid: {}/{} succeeded, {:.2f} s wall, {:.2f} s CPU\n", ok_ours, pairs.size(), wall_ours, cpu_ours);
  fmt::print("Open3D:  {}/{} succeeded, {:.2f} s wall, {:.2f} s CPU\n", ok_theirs, pairs.size(), wall_theirs, cpu_theirs);
  fmt::print("time ratio Open3D / texgrid: {:.2f}x wall, {:.2f}x CPU\n", wall_theirs / wall_ours, cpu_theirs / cpu_ours);
  return 0;
}
