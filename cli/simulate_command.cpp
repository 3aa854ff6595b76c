// texgrid simulate WORLD.yaml -o DIR [--seed N] [--preset small|demo|building|full] [--bag]: synthetic scans, a
// robot run (also as a rosbag2 folder with --bag) and a world mesh with ground truth (sim/).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <numeric>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "formats/robot_log.hpp"
#include "formats/rosbag/log_bag.hpp"
#include "sim/simulate.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::cli {

/// Every name sim::simulate_world writes under DIR.
const std::string kWritten[] = {"scans/scan_*.ply",     "scans.yaml",          "scans_groundtruth.yaml",
                                "robot/log.clf",        "robot/images.csv",    "robot/camera.yaml",
                                "robot/groundtruth.tum", "robot/images/*.png", "world.glb", "robot_bag/"};

Command add_simulate_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("simulate", describe_command("simulate"));
  struct Options {
    std::string world;
    std::string out;
    std::uint64_t seed = 1;
    std::string preset = "small";
    bool bag = false;  ///< also DIR/robot_bag: the robot run as a rosbag2 folder
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("WORLD", opts->world, "World file (sample_data/worlds/*.yaml)")->required();
  sub->add_option("-o,--output", opts->out, "Output folder")->required();
  sub->add_option("--seed", opts->seed, "Random seed: same seed, same files")->capture_default_str();
  sub->add_option("--preset", opts->preset, "small (seconds, for tests), demo (whole loop, coarse scans), building (every station of a "
                 "storeyed world, coarse) or full (paper scale)")
      ->check(CLI::IsMember({"small", "demo", "building", "full"}))
      ->capture_default_str();
  sub->add_flag("--bag", opts->bag,
                "Also write the robot run as a rosbag2 folder DIR/robot_bag (/scan, /odom, /tf, /tf_static, /ground_truth)");
  return {sub, [opts, &global] {
            const auto start = std::chrono::steady_clock::now();
            auto world = sim::load_world(opts->world);
            if (!world) return report(world.error());
            const std::filesystem::path inputs[] = {opts->world};
            if (auto st = refuse_overwriting_inputs_in(opts->out, kWritten, inputs); !st) return report(st);
            auto config = sim::preset_config(opts->preset);
            if (!config) return report(config.error());
            config->seed = opts->seed;
            ProgressBar bar("simulating " + world->name, global.quiet);
            auto summary = sim::simulate_world(*world, *config, opts->out, [&](double f) { bar.update(f); });
            bar.finish();
            if (!summary) return report(summary.error());
            if (opts->bag) {  // the run as written, so the bag and the log folder hold the same numbers
              const std::filesystem::path out(opts->out);
              std::vector<std::string> runs = {""};  // one run, or one per storey: robot[_bag]/storey_K
              if (!world->storeys.empty()) runs.clear();
              for (std::size_t k = 0; k < world->storeys.size(); ++k) runs.push_back(fmt::format("storey_{}", k));
              for (const std::string& run : runs) {
                auto log = formats::read_robot_log(out / "robot" / run);
                if (!log) return report(log.error());
                std::error_code ec;
                if (!run.empty()) std::filesystem::create_directories(out / "robot_bag", ec);
                const auto bag_dir = run.empty() ? out / "robot_bag" : out / "robot_bag" / run;
                if (auto st = formats::rosbag::write_robot_log_bag(bag_dir, *log); !st) return report(st);
              }
            }
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const std::size_t points =
                std::accumulate(summary->scan_points.begin(), summary->scan_points.end(), std::size_t{0});
            spdlog::info("{}: {} scans ({} points), {} robot frames over {:.1f} m, in {:.1f} s -> {}", world->name,
                         summary->scan_points.size(), points, summary->robot_frames, summary->robot_distance_m, secs,
                         opts->out);
            return 0;
          }};
}

}  // namespace texgrid::cli
