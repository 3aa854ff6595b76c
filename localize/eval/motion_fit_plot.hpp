#pragma once
// The fitted motion model's residuals against its distributions: per noise term, the histogram
// density of the standardized residuals beside the standard normal the fit says they follow.
#include <opencv2/core.hpp>

#include "localize/core/motion_fit.hpp"

namespace texgrid::localize {

cv::Mat plot_motion_residuals(const MotionFit& fit);

}  // namespace texgrid::localize
