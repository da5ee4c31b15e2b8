#include "measures.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkvol::cli {

double relative_rmse_rgb(const Image& test, const Image& reference) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double err = 0.0, ref = 0.0;
  for (std::size_t i = 0; i < reference.rgba.size() && i < test.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = double(test.rgba[i]) - double(reference.rgba[i]);
    err += std::isfinite(d) ? d * d : kInf;
    ref += double(reference.rgba[i]) * double(reference.rgba[i]);
  }
  return ref > 0.0 ? std::sqrt(err / ref) : (err > 0.0 ? kInf : 0.0);
}

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace vkvol::cli
