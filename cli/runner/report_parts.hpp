#pragma once
// The parts of report.html that stages contribute; each stage kind's add_to_report fills them.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace texgrid::pipeline {

struct StageOutcome;

struct ReportParts {
  std::filesystem::path page_dir;  ///< the folder of report.html: images are linked relative to it
  std::string floor_maps;  ///< <figure>s: the floor maps
  std::string plots;       ///< <figure>s: trajectories, errors, particle clouds
  std::string triptychs;   ///< <figure>s: camera image / render / difference
  std::string sweep;       ///< the sensor-disagreement section (seed paper, Fig. 3)
  std::filesystem::path mesh;  ///< the pipeline's first .glb mesh, for its 3D view
  nlohmann::json paths = nlohmann::json::array();  ///< [{name, points: [[x, y, z], ...]}]: trajectories in the 3D view
  std::string files_prefix = "report_files/";  ///< where this pipeline's generated files go, relative to the page
  std::vector<std::pair<std::filesystem::path, std::string>> files;  ///< generated files (charts) beside the page
};

/// Text for the page: <, >, & and " escaped.
std::string escape_html(const std::string& s);
/// The seed paper's Fig. 3 in full from a sweep stage's run folders (report_fig3.cpp); its charts
/// go to parts.files.
std::string fig3_section(const StageOutcome& stage, ReportParts& parts);

/// Adds a stage's figures (floor maps, plots, the sweep's chart, the 3D mesh) by its kind.
void add_to_report(const StageOutcome& stage, ReportParts& parts);

void report_nothing(const StageOutcome& stage, ReportParts& parts);
void report_floor(const StageOutcome& stage, ReportParts& parts);
void report_mesh(const StageOutcome& stage, ReportParts& parts);
void report_localize(const StageOutcome& stage, ReportParts& parts);
void report_sweep(const StageOutcome& stage, ReportParts& parts);
void report_eval(const StageOutcome& stage, ReportParts& parts);

}  // namespace texgrid::pipeline
