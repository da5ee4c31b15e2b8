// Small measures more than one command reports: an image's error over its colour channels and
// the median of a list of timings.
#pragma once

#include <vector>

#include "vkvol/image.h"

namespace vkvol::cli {

// Relative RMSE over RGB only. compare_images counts alpha too, which is 1 wherever the background
// is opaque and so dilutes what the eye sees; multiple scattering's noise estimate is over RGB.
// A non-finite difference gives infinity.
double relative_rmse_rgb(const Image& test, const Image& reference);

// The median (the upper one of an even count); NaN for an empty list.
double median(std::vector<double> values);

}  // namespace vkvol::cli
