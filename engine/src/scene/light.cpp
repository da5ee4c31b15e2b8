#include "vkvol/light.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace vkvol {
namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

Result<void> Light::validate() const {
  const auto bad = [](const std::string& m) { return make_error(ErrorCode::InvalidArgument, "light: " + m); };
  if (type != LightType::Directional && type != LightType::Point) return bad("type has an unknown value");
  if (type == LightType::Directional && (!finite(direction) || !(glm::length(direction) > 0.0)))
    return bad("direction must be a finite, non-zero vector");
  if (type == LightType::Point && !finite(position)) return bad("position must be finite");
  static constexpr const char* kChannel[3] = {"r", "g", "b"};
  for (int c = 0; c < 3; ++c)
    if (!(color[c] >= 0.0 && color[c] <= kMaxRadiance))
      return bad(std::string("color.") + kChannel[c] + " must be in [0, " + text(kMaxRadiance) + "] (got " +
                 text(color[c]) + ")");
  if (!(intensity >= 0.0 && intensity <= kMaxRadiance))
    return bad("intensity must be in [0, " + text(kMaxRadiance) + "] (got " + text(intensity) + ")");
  if (!(intensity * std::max({color.r, color.g, color.b}) <= kMaxRadiance))
    return bad("intensity × color must be at most " + text(kMaxRadiance));
  return {};
}

}  // namespace vkvol
