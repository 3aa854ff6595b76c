#pragma once
// report.html: what a pipeline run produced -- floor maps, trajectories over the map, particle
// clouds, camera / render / difference triptychs, the camera-vs-laser disagreement, registration and
// timing tables, and per pipeline an interactive 3D view of its mesh with the localized trajectories.
// The page is small and opens at once: images are linked from the stage folders beside it and load
// lazily; three.js and the meshes (as scripts, which browsers load from file:// where fetch is
// refused) lie in report_files/ and load after the page. Nothing is fetched from the network.
#include <filesystem>
#include <string>
#include <utility>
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

/// The page and the files beside it (paths relative to the page's folder).
struct ReportPage {
  std::string html;
  std::vector<std::pair<std::filesystem::path, std::string>> files;
};

/// The page for `page_dir`/report.html (no file access besides reading the runs' artefacts).
ReportPage render_report(const std::vector<PipelineRun>& runs, const ReportAssets& assets,
                         const std::filesystem::path& page_dir);

/// Writes `path` and its report_files/, each file atomically.
Status write_report(const std::filesystem::path& path, const std::vector<PipelineRun>& runs,
                    const ReportAssets& assets);

}  // namespace texgrid::pipeline
