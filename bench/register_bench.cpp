// texgrid registration vs Open3D point-to-plane ICP (bench/open3d_icp.py, Debian's python3-open3d)
// on the same clouds from the same initial poses, in one run: time and error per scan, and ratios.
// Cases: the simulated lab (sample_data/worlds/lab.yaml, `register_bench [full|small]`, default
// full: nine stations at 0.06 deg) from `texgrid simulate`'s hand-placement errors (+-0.3 m,
// +-5 deg yaw, +-1 deg tilt) and from larger ones (+-0.5 m, +-10 deg yaw); PCL's two real room scans
// (from the tutorial's guess and from a worse one; no ground truth: the reference is the PCL NDT
// tutorial's own procedure run here with PCL, independent of both tools, from the tutorial's guess
// with its parameters; fitness is shown for both tools); a synthetic ring of six
// stations with known poses; 17 real 7-Scenes kitchen frames, SUN3D frames 0-2 and MRPT's four
// Kinect views from their published poses moved 5 cm / 3 deg and 15 cm / 8 deg (the reference: the
// published poses), and the room pair likewise about the NDT reference.
// Open3D gets texgrid's preprocessed clouds (voxels, outliers): bench/open3d_icp.py prepares each
// scan once per level (voxels, normals), timed apart ("prep"), then aligns to the prepared clouds
// of the scans before it ("icp"). texgrid is timed from the raw scans ("all") and without its
// preprocessing ("align": from the same preprocessed clouds, its per-level voxels and covariances
// included; register_scans reports the preprocessing's wall time). Wall and CPU seconds (all
// threads; texgrid TBB, Open3D OpenMP, both at their default = all cores; Open3D with passive
// OpenMP waits unless OMP_WAIT_POLICY is set) for both; ratios of each
// tool's median round over alternating rounds: with Open3D's preparation (prep + icp against
// align) and without it (icp alone against align, which still holds texgrid's per-level work).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <random>
#include <tuple>

#include <pcl/filters/approximate_voxel_grid.h>
#include <pcl/registration/ndt.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include "formats/cloud_io.hpp"
#include "pipeline/register/registration.hpp"
#include "testing/data_paths.hpp"
#include "testing/register_fixtures.hpp"
#include "testing/register_lab.hpp"
#include "testing/register_real_sets.hpp"
#include "testing/register_seven_scenes.hpp"

namespace {
namespace fs = std::filesystem;
using namespace texgrid;
using formats::Pose3;

struct Case {
  std::string name;
  std::vector<pipeline::ScanInput> scans;
  std::vector<Pose3> reference;  ///< ground truth, published poses, or the PCL NDT tutorial's result
  double voxel_m = 0.05;
  std::vector<double> levels_m;
  double overlap_radius_m = 0.5;
};

struct Run {
  std::vector<Pose3> poses;
  double seconds = 0.0;             ///< wall; Open3D: its ICP alone
  double cpu_seconds = 0.0;         ///< user + system, all threads; Open3D: its ICP alone
  double preprocess_seconds = 0.0;  ///< texgrid: preprocessing alone (voxels, outliers), within the run; Open3D: prep
  double preprocess_cpu = 0.0;      ///< CPU seconds of the preprocessing (texgrid) or prep (Open3D)
};

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

pipeline::RegistrationConfig config_for(const Case& c) {
  pipeline::RegistrationConfig config;
  config.preprocess.voxel_m = config.map_voxel_m = c.voxel_m;
  config.pair.levels_m = c.levels_m;
  config.pair.min_fitness = 0.2;
  config.overlap_radius_m = c.overlap_radius_m;
  config.preprocess.normal_neighbors = 0;  // register_scans makes its own per level
  if (const char* n = std::getenv("TEXGRID_SOURCE_POINTS"))  // while tuning: --source-points
    config.pair.max_source_points = static_cast<std::size_t>(std::atol(n));
  return config;
}

Run run_texgrid(const Case& c) {
  Run run;
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  auto report = pipeline::register_scans(c.scans, config_for(c));
  run.seconds = seconds_since(start);
  run.cpu_seconds = process_cpu_seconds() - cpu_start;
  if (report) {  // measured inside the same run
    run.preprocess_seconds = report->preprocess_seconds;
    run.preprocess_cpu = report->preprocess_cpu_seconds;
  }
  if (!report) {  // reported in the table as the initial poses, with the reason here
    fmt::print("texgrid FAILED on {}: {}\n", c.name, report.error().message);
    for (const auto& scan : c.scans) run.poses.push_back(scan.T_world_scanner);
    return run;
  }
  for (const auto& s : report->scans) run.poses.push_back(s.T_world_scanner);
  return run;
}

nlohmann::json matrix(const Pose3& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

/// Writes texgrid's preprocessed clouds and the job file, runs Open3D, reads its poses.
std::map<std::string, Run> run_open3d(const std::vector<Case>& cases, const fs::path& dir) {
  nlohmann::json spec = {{"factor", 3.0}};
  spec["jobs"] = nlohmann::json::array();
  for (const auto& c : cases) {
    nlohmann::json job = {{"name", c.name}, {"scans", nlohmann::json::array()}};
    for (const auto& s : c.scans) {
      auto pre = pipeline::preprocess_scan(s.cloud, config_for(c).preprocess, s.id);
      const fs::path file = dir / (c.name + "_" + s.id + ".ply");
      if (!pre || !formats::write_cloud(file, *pre).ok()) throw std::runtime_error("cannot write " + file.string());
      job["scans"].push_back({{"file", file.string()}, {"init", matrix(s.T_world_scanner)}});
    }
    job["levels"] = c.levels_m;
    spec["jobs"].push_back(job);
  }
  std::ofstream(dir / "job.json") << spec.dump();
  // OpenMP threads that spin while waiting count as CPU seconds: on a shared machine libgomp's
  // default spin makes Open3D's CPU several times what its work needs (kitchen ICP 1.7-5.9 s
  // against 0.26-0.28 s passive), so Open3D runs with passive waits unless the caller sets a policy.
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const std::string cmd = fmt::format("OMP_WAIT_POLICY={} /usr/bin/python3 '{}/open3d_icp.py' '{}' '{}'",
                                      policy ? policy : "PASSIVE", TEXGRID_BENCH_DIR, (dir / "job.json").string(),
                                      (dir / "result.json").string());
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("open3d_icp.py failed: " + cmd);
  const auto result = nlohmann::json::parse(std::ifstream(dir / "result.json"));
  std::map<std::string, Run> out;
  for (const auto& c : cases) {
    Run run;
    run.seconds = result[c.name]["icp_seconds"];
    run.cpu_seconds = result[c.name]["icp_cpu"];
    run.preprocess_seconds = result[c.name]["prepare_seconds"];
    run.preprocess_cpu = result[c.name]["prepare_cpu"];
    for (const auto& m : result[c.name]["poses"]) {
      Eigen::Matrix4d M;
      for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) M(r, k) = m[r][k];
      run.poses.emplace_back(M);
    }
    out[c.name] = run;
  }
  return out;
}

Case ring_case() {
  const auto room = test::make_room(0.04F);
  Case c{"synthetic_ring6", {}, {}, 0.05, {0.4, 0.1, 0.05}};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> shift(-0.3, 0.3), turn(-0.1, 0.1);
  for (int k = 0; k < 6; ++k) {
    const double a = 2.0 * M_PI * k / 6.0;
    const Pose3 truth = test::station(5.0 + 3.0 * std::cos(a), 3.5 + 2.2 * std::sin(a), 1.2, a + 0.3 * k);
    const Pose3 init = k == 0 ? truth : truth * test::station(shift(rng), shift(rng), 0.0, turn(rng));
    c.scans.push_back({fmt::format("s{}", k), test::view_from(room, truth, 4.5, 0.003, 40 + k), init});
    c.reference.push_back(truth);
  }
  return c;
}

/// The lab from the simulator's hand-placement errors, and from +-0.5 m / +-10 deg yaw ones.
std::vector<Case> lab_cases(const std::string& preset) {
  const auto lab = test::simulated_lab(preset, {}, 1);
  Case typical{"lab_" + preset, lab.scans, lab.truth, 0.05, {0.4, 0.1, 0.05}};
  Case large = typical;
  large.name = "lab_" + preset + "_0.5m_10deg";
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 1; k < large.scans.size(); ++k)
    large.scans[k].T_world_scanner = test::station(0.5 * (k % 2 ? 1 : -1), 0.5 * u(rng), 0.0, 0.0) * lab.truth[k] *
                                     test::station(0.0, 0.0, 0.0, (k % 2 ? -10.0 : 10.0) * M_PI / 180.0);
  return {typical, large};
}

std::string load() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// The seeded start errors of the real sets: name, shift [m], turn [deg].
std::vector<std::tuple<std::string, double, double>> seeded_starts() {
  return {{"5cm_3deg", 0.05, 3.0}, {"15cm_8deg", 0.15, 8.0}};
}

/// PCL's NDT tutorial (normal_distributions_transform.cpp): the source scan through
/// ApproximateVoxelGrid at 0.2 m, NDT resolution 1 m, step 0.1, 35 iterations, from its guess,
/// against the whole target scan; transformation epsilon 1e-4 instead of the tutorial's 0.01, at
/// which PCL 1.13 stops after its first step (9.5 cm from the guess, converged in 18 at 1e-4; PCL's
/// GICP from the same guess ends 1.2 cm from it). Returns T_target_source.
Pose3 pcl_tutorial_ndt(const formats::ColorCloud& target, const formats::ColorCloud& source, const Pose3& guess) {
  const auto to_pcl = [](const formats::ColorCloud& c) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : c.points)
      if (p.allFinite()) out->push_back({p.x(), p.y(), p.z()});
    return out;
  };
  auto target_pcl = to_pcl(target), source_pcl = to_pcl(source);
  pcl::PointCloud<pcl::PointXYZ>::Ptr filtered(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::ApproximateVoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(0.2F, 0.2F, 0.2F);
  grid.setInputCloud(source_pcl);
  grid.filter(*filtered);
  pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
  ndt.setTransformationEpsilon(1e-4);
  ndt.setStepSize(0.1);
  ndt.setResolution(1.0F);
  ndt.setMaximumIterations(35);
  ndt.setInputSource(filtered);
  ndt.setInputTarget(target_pcl);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  ndt.align(aligned, guess.matrix().cast<float>());
  const Pose3 result(ndt.getFinalTransformation().cast<double>());
  fmt::print("room reference: PCL NDT tutorial, converged {}, fitness {:.4f}, {} iterations, {:.3f} m / {:.2f} deg "
             "from the tutorial's guess\n",
             ndt.hasConverged(), ndt.getFitnessScore(), ndt.getFinalNumIteration(),
             (result.translation() - guess.translation()).norm(),
             Eigen::AngleAxisd(result.linear() * guess.linear().transpose()).angle() * 180 / M_PI);
  return result;
}

std::vector<Case> room_cases() {
  const fs::path dir = texgrid::testing::real_data("pcl_room_scans");
  if (!fs::exists(dir)) return {};
  auto a = formats::read_cloud(dir / "room_scan1.pcd");
  auto b = formats::read_cloud(dir / "room_scan2.pcd");
  if (!a || !b) return {};
  const Pose3 tutorial = test::station(1.79387, 0.720047, 0.0, 0.6931);
  const Pose3 worse = tutorial * test::station(0.45, -0.4, 0.0, -10.0 * M_PI / 180.0);
  Case t{"room_tutorial_guess", {{"scan1", a->cloud, Pose3::Identity()}, {"scan2", b->cloud, tutorial}}, {}, 0.1,
         {0.4, 0.2, 0.1}};
  Case w = t;
  w.name = "room_worse_guess";
  w.scans[1].T_world_scanner = worse;
  const Pose3 reference = pcl_tutorial_ndt(a->cloud, b->cloud, tutorial);
  t.reference = w.reference = {Pose3::Identity(), reference};
  std::vector<Case> out = {t, w};
  // The seeded starts about the NDT reference.
  for (const auto& [name, shift_m, turn_deg] : seeded_starts()) {
    Case s = t;
    s.name = "room_" + name;
    s.scans[1].T_world_scanner = s.reference[1] * test::seeded_error(1, shift_m, turn_deg * M_PI / 180.0);
    out.push_back(std::move(s));
  }
  return out;
}

/// SUN3D frames 0-2 and MRPT's Kinect views from their published poses moved 5 cm / 3 deg and
/// 15 cm / 8 deg (tests/register_real_sets.hpp); the reference is the published poses.
std::vector<Case> other_real_cases() {
  std::vector<Case> out;
  for (const auto& [name, shift_m, turn_deg] : seeded_starts()) {
    const double turn = turn_deg * M_PI / 180.0;
    for (auto [prefix, set] : {std::pair{"sun3d_", test::sun3d_frames(shift_m, turn)},
                               std::pair{"mrpt_", test::mrpt_views(shift_m, turn)}}) {
      if (set.scans.empty()) continue;
      out.push_back({prefix + name, std::move(set.scans), std::move(set.published), set.voxel_m, set.levels_m,
                     set.overlap_radius_m});
    }
  }
  return out;
}

/// 17 real 7-Scenes kitchen frames (Kinect, handheld) from the published poses themselves (where
/// each tool's own optimum lies) and moved 5 cm / 3 deg and 15 cm / 8 deg
/// (tests/register_seven_scenes.hpp); the reference is the published poses.
std::vector<Case> seven_scenes_cases() {
  std::vector<Case> out;
  const std::vector<std::tuple<std::string, double, double>> starts = {
      {"7scenes_published", 0.0, 0.0}, {"7scenes_5cm_3deg", 0.05, 3.0}, {"7scenes_15cm_8deg", 0.15, 8.0}};
  for (const auto& [name, shift_m, turn_deg] : starts) {
    auto set = test::seven_scenes(3, shift_m, turn_deg * M_PI / 180.0);
    if (set.scans.empty()) return {};
    out.push_back({name, std::move(set.scans), std::move(set.published), 0.05, {0.4, 0.1, 0.05}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (std::getenv("TEXGRID_VERBOSE")) spdlog::set_level(spdlog::level::debug);  // per-scan and per-pair timings
  // TEXGRID_THREADS=n: texgrid's TBB threads (Open3D's: OMP_NUM_THREADS), for a per-core comparison.
  const char* threads = std::getenv("TEXGRID_THREADS");
  const tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism,
                                         threads ? std::max(1, std::atoi(threads))
                                                 : static_cast<int>(tbb::global_control::active_value(
                                                       tbb::global_control::max_allowed_parallelism)));
  const std::string preset = argc > 1 ? argv[1] : "full";
  if (preset != "full" && preset != "small") {
    fmt::print(stderr, "usage: register_bench [full|small]\n");
    return 1;
  }
  const fs::path dir = fs::temp_directory_path() / fmt::format("texgrid_register_bench_{}", ::getpid());
  fs::create_directories(dir);
  fmt::print("load average at start: {}\n", load());
  std::vector<Case> cases = lab_cases(preset);
  for (auto& c : room_cases()) cases.push_back(std::move(c));
  for (auto& c : seven_scenes_cases()) cases.push_back(std::move(c));
  for (auto& c : other_real_cases()) cases.push_back(std::move(c));
  cases.push_back(ring_case());
  if (const char* only = std::getenv("TEXGRID_REGISTER_ONLY")) {  // cases, e.g. "lab_full,sun3d_5cm_3deg", while tuning
    const std::string list = std::string(",") + only + ",";
    std::erase_if(cases, [&](const Case& c) {
      return list.find("," + c.name + ",") == std::string::npos;
    });
  }
  // Rounds of texgrid then Open3D, alternating, so that a slower spell of the machine falls on
  // both; the table shows each case's median round (TEXGRID_REGISTER_ROUNDS, default 3).
  const char* rounds_env = std::getenv("TEXGRID_REGISTER_ROUNDS");
  const int rounds = std::max(1, rounds_env ? std::atoi(rounds_env) : 3);
  std::map<std::string, std::vector<Run>> ours_runs, theirs_runs;
  for (int r = 0; r < rounds; ++r) {
    for (const auto& c : cases) ours_runs[c.name].push_back(run_texgrid(c));
    for (auto& [name, run] : run_open3d(cases, dir)) theirs_runs[name].push_back(std::move(run));
  }
  const auto median = [](std::vector<Run> runs, bool align_only) {
    const auto key = [&](const Run& r) { return align_only ? r.seconds - r.preprocess_seconds : r.seconds + r.preprocess_seconds; };
    std::sort(runs.begin(), runs.end(), [&](const Run& a, const Run& b) { return key(a) < key(b); });
    return runs[runs.size() / 2];
  };
  std::map<std::string, Run> ours, theirs;
  for (const auto& c : cases) {
    ours[c.name] = median(ours_runs[c.name], true);
    theirs[c.name] = median(theirs_runs[c.name], false);
    std::string each;
    for (std::size_t r = 0; r < ours_runs[c.name].size(); ++r)
      each += fmt::format(" {:.2f}/{:.2f}", ours_runs[c.name][r].seconds - ours_runs[c.name][r].preprocess_seconds,
                          theirs_runs[c.name][r].seconds + theirs_runs[c.name][r].preprocess_seconds);
    fmt::print("{:<24} rounds (texgrid align / open3d prep+icp s):{}\n", c.name, each);
  }
  fmt::print("{:<24} {:<8} {:>14} {:>14} {:>9} {:>9}\n", "case", "scan", "texgrid cm/deg", "open3d cm/deg",
             "fit tg", "fit o3d");
  for (const auto& c : cases) {
    const auto& base = c.scans.front().cloud;
    double worst[4] = {0, 0, 0, 0};
    for (std::size_t k = 1; k < c.scans.size(); ++k) {
      const auto e1 = test::pose_error(c.reference[k], ours[c.name].poses[k]);
      const auto e2 = test::pose_error(c.reference[k], theirs[c.name].poses[k]);
      const auto fit = [&](const Pose3& T) {
        return c.scans.size() == 2 ? pipeline::estimate_overlap(base, c.scans[1].cloud, T, 2.0 * c.voxel_m) : NAN;
      };
      const double row[4] = {100 * e1.translation_m, e1.rotation_rad * 180 / M_PI, 100 * e2.translation_m,
                             e2.rotation_rad * 180 / M_PI};
      for (int i = 0; i < 4; ++i) worst[i] = std::max(worst[i], row[i]);
      fmt::print("{:<24} {:<8} {:>6.2f}/{:<7.3f} {:>6.2f}/{:<7.3f} {:>9.3f} {:>9.3f}\n", c.name, c.scans[k].id, row[0],
                 row[1], row[2], row[3], fit(ours[c.name].poses[k]), fit(theirs[c.name].poses[k]));
    }
    fmt::print("{:<24} {:<8} {:>6.2f}/{:<7.3f} {:>6.2f}/{:<7.3f}\n", c.name, "worst", worst[0], worst[1], worst[2],
               worst[3]);
  }
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* omp_threads = std::getenv("OMP_NUM_THREADS");
  fmt::print("\nthreads: texgrid TBB {}, Open3D OpenMP {} ({} cores), OMP_WAIT_POLICY={}; s = wall, cpu = user + "
             "system of all threads\n", threads ? threads : "default", omp_threads ? omp_threads : "default",
             sysconf(_SC_NPROCESSORS_ONLN), policy ? policy : "PASSIVE");
  fmt::print("{:<24} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>15} {:>15}\n", "case", "tg all", "tg align",
             "cpu", "o3d prep", "cpu", "o3d icp", "cpu", "", "with prep x", "icp alone x");
  for (const auto& c : cases) {
    const auto& t = ours[c.name];
    const auto& o = theirs[c.name];
    const double align = std::max(t.seconds - t.preprocess_seconds, 1e-6);
    // texgrid's CPU for "align": its run's CPU less its preprocessing's (both measured in the run).
    const double align_cpu = std::max(t.cpu_seconds - t.preprocess_cpu, 1e-6);
    fmt::print("{:<24} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8} {:>6.2f}/{:<6.2f}cpu "
               "{:>6.2f}/{:<6.2f}cpu\n",
               c.name, t.seconds, align, align_cpu, o.preprocess_seconds, o.preprocess_cpu, o.seconds, o.cpu_seconds,
               "", (o.seconds + o.preprocess_seconds) / align, (o.cpu_seconds + o.preprocess_cpu) / align_cpu,
               o.seconds / align, o.cpu_seconds / align_cpu);
  }
  fmt::print("load average at end: {}\n", load());
  if (const char* keep = std::getenv("TEXGRID_REGISTER_KEEP")) {  // the clouds, Open3D's job and both tools' poses
    nlohmann::json poses;
    for (const auto& c : cases) {
      poses[c.name] = {{"ids", nlohmann::json::array()}, {"texgrid", nlohmann::json::array()},
                       {"open3d", nlohmann::json::array()}, {"reference", nlohmann::json::array()}};
      for (std::size_t k = 0; k < c.scans.size(); ++k) {
        poses[c.name]["ids"].push_back(c.scans[k].id);
        poses[c.name]["texgrid"].push_back(matrix(ours[c.name].poses[k]));
        poses[c.name]["open3d"].push_back(matrix(theirs[c.name].poses[k]));
        poses[c.name]["reference"].push_back(c.reference.empty() ? nlohmann::json() : matrix(c.reference[k]));
      }
    }
    std::ofstream(dir / "poses.json") << poses.dump();
    fs::create_directories(keep);
    fs::copy(dir, keep, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    fmt::print("clouds, job and poses kept in {}\n", keep);
  }
  fs::remove_all(dir);
  return 0;
}
