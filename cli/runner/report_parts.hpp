#pragma once
// The parts of report.html that stages contribute; each stage kind's add_to_report fills them.
#include <string>

namespace texgrid::pipeline {

struct StageOutcome;

struct ReportParts {
  std::string floor_maps;  ///< <figure>s: the floor maps
  std::string plots;       ///< <figure>s: trajectories, errors, particle clouds
  std::string triptychs;   ///< <figure>s: camera image / render / difference
  std::string sweep;       ///< the sensor-disagreement section (seed paper, Fig. 3)
  std::string glb;         ///< bytes of the first .glb mesh, for the 3D view
};

void report_nothing(const StageOutcome& stage, ReportParts& parts);
void report_floor(const StageOutcome& stage, ReportParts& parts);
void report_mesh(const StageOutcome& stage, ReportParts& parts);
void report_localize(const StageOutcome& stage, ReportParts& parts);
void report_sweep(const StageOutcome& stage, ReportParts& parts);
void report_eval(const StageOutcome& stage, ReportParts& parts);

}  // namespace texgrid::pipeline
