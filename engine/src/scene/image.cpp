#include "vkvol/image.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace vkvol {

namespace {
// PSNR of identical images is infinite; outputs (JSON, logs) get a finite cap (±) instead.
constexpr double kMaxPsnrDb = 999.0;
}  // namespace

glm::vec4 Image::pixel(int x, int y) const {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const float* p = &rgba[(std::size_t(y) * width + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}

void Image::set_pixel(int x, int y, glm::vec4 v) {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  float* p = &rgba[(std::size_t(y) * width + x) * 4];
  p[0] = v.r;
  p[1] = v.g;
  p[2] = v.b;
  p[3] = v.a;
}

bool Image::all_finite() const {
  return std::all_of(rgba.begin(), rgba.end(), [](float v) { return std::isfinite(v); });
}

ImageError compare_images(const Image& test, const Image& reference) {
  // Sizes must match (a programmer error otherwise); release builds report an infinite error.
  assert(test.width == reference.width && test.height == reference.height &&
         test.rgba.size() == reference.rgba.size());
  ImageError e;
  if (test.width != reference.width || test.height != reference.height ||
      test.rgba.size() != reference.rgba.size()) {
    const double inf = std::numeric_limits<double>::infinity();
    e.rmse = e.relative_rmse = inf;
    e.psnr_db = 0.0;
    for (double& m : e.max_abs) m = inf;
    return e;
  }
  const std::size_t n = reference.rgba.size();
  if (n == 0) {
    e.psnr_db = kMaxPsnrDb;
    return e;
  }
  double sum_sq_err = 0.0, sum_sq_ref = 0.0, peak = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = reference.rgba[i], t = test.rgba[i];
    // A NaN or infinity in either image is an infinite error, not a silently ignored one.
    double d = t - r;
    if (!std::isfinite(d)) d = std::numeric_limits<double>::infinity();
    sum_sq_err += d * d;
    sum_sq_ref += r * r;
    peak = std::max(peak, r);
    e.max_abs[i % 4] = std::max(e.max_abs[i % 4], std::abs(d));
  }
  e.rmse = std::sqrt(sum_sq_err / double(n));
  const double rms_ref = std::sqrt(sum_sq_ref / double(n));
  e.relative_rmse = rms_ref > 0.0 ? e.rmse / rms_ref : e.rmse;
  e.psnr_db = e.rmse > 0.0 ? std::clamp(20.0 * std::log10(peak / e.rmse), -kMaxPsnrDb, kMaxPsnrDb)
                           : kMaxPsnrDb;
  return e;
}

}  // namespace vkvol
