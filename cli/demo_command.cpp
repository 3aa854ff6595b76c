// texgrid demo [-o DIR]: the README's main job. Simulates the lab and the hallway and runs the whole
// pipeline on both (both grid backends, laser / camera / floorline localization, the kidnapped
// robot, the particle sweep), maps the real room scans beside them, writes report.html.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <iostream>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/pipeline_table.hpp"
#include "cli/subprocess.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/report.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/work_folder_lock.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

namespace {

fs::path sample_data_dir(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* env = std::getenv("TEXGRID_SAMPLE_DATA")) return env;
  return TEXGRID_SAMPLE_DATA_DIR;
}

/// The sample pipelines NAMES, refused when running them into `out` would overwrite one of their inputs.
Result<std::vector<pipeline::PipelineSpec>> read_specs(const fs::path& samples, const std::vector<std::string>& names,
                                                       const fs::path& out) {
  std::vector<pipeline::PipelineSpec> specs;
  std::vector<fs::path> inputs;
  std::vector<std::string> written = {"report.html"};
  for (const auto& name : names) {
    auto spec = pipeline::read_pipeline_spec(samples / "pipelines" / (name + ".yaml"));
    if (!spec) return spec.error();
    const auto files = pipeline_input_files(*spec);
    inputs.insert(inputs.end(), files.begin(), files.end());
    written.push_back(name + "/");
    specs.push_back(std::move(*spec));
  }
  if (auto st = refuse_overwriting_inputs_in(out, written, inputs); !st) return st.error();
  return specs;
}

}  // namespace

Command add_demo_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("demo", describe_command("demo"));
  struct Options {
    std::string out = "texgrid_demo";
    std::string sample_data;
    std::vector<std::string> pipelines = {"lab", "hallway", "room"};
    std::string preset;
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("-o,--output", opts->out, "Output folder (one work folder per pipeline + report.html)");
  sub->add_option("--pipelines", opts->pipelines, "Sample pipelines to run (sample_data/pipelines/NAME.yaml)")
      ->delimiter(',');
  sub->add_option("--sample-data", opts->sample_data, "The sample_data folder (default: the source tree's)");
  sub->add_option("--preset", opts->preset,
                  "Simulation preset of the simulated pipelines instead of their files' (small: a quick look)")
      ->check(CLI::IsMember({"small", "demo", "building", "full"}));
  sub->add_flag("--force", opts->force, "Re-run every stage even when unchanged");
  return {sub, [opts, &global] {
            const fs::path samples = sample_data_dir(opts->sample_data);
            const fs::path out = fs::absolute(opts->out);
            auto specs = read_specs(samples, opts->pipelines, out);
            if (!specs) return report(specs.error());
            if (!opts->preset.empty())
              for (auto& spec : *specs)
                if (spec.simulate) spec.simulate->preset = opts->preset;
            // One demo per output folder, and no `texgrid run` in one of its work folders meanwhile.
            auto lock = pipeline::lock_work_folder(out);
            if (!lock) return report(lock.error());
            std::vector<pipeline::PipelineRun> runs;
            for (std::size_t k = 0; k < specs->size(); ++k) {
              const std::string& name = opts->pipelines[k];
              const pipeline::PipelineSpec& spec = (*specs)[k];
              const fs::path workdir = out / name;
              const auto stages = pipeline::plan_pipeline(spec, workdir);
              auto work_lock = pipeline::lock_work_folder(workdir);
              if (!work_lock) return report(work_lock.error());
              std::size_t done = 0;
              auto runner = [&](const std::vector<std::string>& args, const fs::path& stdout_file) {
                std::vector<std::string> a = args;
                if (global.quiet) a.push_back("--quiet");
                return run_self(a, stdout_file);
              };
              auto on_done = [&](const pipeline::StageOutcome& o) {
                if (!global.quiet)
                  std::cerr << fmt::format("[{} {}/{}] {} {} ({:.1f} s)\n", name, ++done, stages.size(), o.name,
                                           o.skipped ? "skipped (unchanged)" : "done", o.seconds);
              };
              auto outcomes = pipeline::run_stages(stages, workdir, {opts->force, "", TEXGRID_VERSION}, runner, on_done);
              if (!outcomes) return report(outcomes.error());
              std::cout << pipeline_table(spec.name, *outcomes);
              runs.push_back({spec.name, workdir, std::move(*outcomes)});
            }
            const auto assets = pipeline::load_report_assets(TEXGRID_VENDOR_DIR);
            if (assets.three_js.empty()) spdlog::warn("three.js not vendored into this build: the report has no 3D view");
            const fs::path report_path = out / "report.html";
            if (auto st = pipeline::write_report(report_path, runs, assets); !st) return report(st);
            std::cout << fmt::format("report: {}\n", report_path.string());
            return 0;
          }};
}

}  // namespace texgrid::cli
