// The bench's plot: speed (x, GPU ms per frame, log) against error (y, relative RMSE, log), one
// colour per technique, the Pareto front of each joined and labelled with its slice counts.
#pragma once

#include <string>
#include <vector>

#include "bench/sweep.h"

namespace vkvol::cli {

std::string svg_text(const std::vector<Point>& points, const std::string& scene, const std::string& subtitle);

}  // namespace vkvol::cli
