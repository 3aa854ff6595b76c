#pragma once
// The reference-free quality of a run over its updates as one picture (plots/quality.png): scan fit
// and the weight near the mean on top, particle spread and the end points' distance to the walls
// below, the converged update marked on both.
#include <opencv2/core.hpp>

#include "localize/eval/run_quality.hpp"

namespace texgrid::localize {

cv::Mat plot_run_quality(const RunQuality& quality, double fit_distance);

}  // namespace texgrid::localize
