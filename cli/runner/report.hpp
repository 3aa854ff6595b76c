#pragma once
// report.html: one self-contained page (images inlined as data URIs, three.js inlined) that shows
// what a pipeline run produced: floor maps, trajectories over the map, particle clouds, camera /
// render / difference triptychs, the camera-vs-laser disagreement, registration and timing tables,
// and an interactive 3D view of the map mesh.
#include <filesystem>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "cli/runner/stage_executor.hpp"

namespace texgrid::pipeline {

struct PipelineRun {
  std::string name;
  std::filesystem::path workdir;
  std::vector<StageOutcome> stages;
};

struct ReportAssets {
  std::string three_js;          ///< three.min.js (r147 UMD build), empty: no 3D view
  std::string gltf_loader_js;    ///< examples/js/loaders/GLTFLoader.js
  std::string orbit_controls_js; ///< examples/js/controls/OrbitControls.js
};

/// Reads the three.js files from `vendor_dir` (the build's vendored npm package). Missing files give
/// empty assets: the page then says the 3D view is unavailable instead of fetching anything.
ReportAssets load_report_assets(const std::filesystem::path& vendor_dir);

/// The page as a string (no file access besides reading the runs' artefacts).
std::string render_report(const std::vector<PipelineRun>& runs, const ReportAssets& assets);

/// Writes `path` atomically.
Status write_report(const std::filesystem::path& path, const std::vector<PipelineRun>& runs,
                    const ReportAssets& assets);

}  // namespace texgrid::pipeline
