#include "slicing/clip.h"

#include <cmath>

namespace vkvol::slicing {

std::vector<glm::dvec3> clip_polygon(std::vector<glm::dvec3> polygon, std::span<const ClipPlane> keep, double tolerance) {
  std::vector<glm::dvec3> out;
  for (const ClipPlane& plane : keep) {
    if (polygon.size() < 3) return {};
    out.clear();
    const std::size_t n = polygon.size();
    auto distance = [&](const glm::dvec3& p) {
      const double d = plane.distance(p);
      return std::abs(d) <= tolerance ? 0.0 : d;
    };
    double da = distance(polygon[n - 1]);
    for (std::size_t i = 0; i < n; ++i) {
      // Edge from the previous vertex a to this one b.
      const glm::dvec3& a = polygon[(i + n - 1) % n];
      const glm::dvec3& b = polygon[i];
      const double db = distance(b);
      if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
      if (db >= 0.0) out.push_back(b);
      da = db;
    }
    // Vertices closer than the tolerance merge (a cut through a corner yields it twice).
    polygon.clear();
    for (const glm::dvec3& p : out)
      if (polygon.empty() || glm::length(p - polygon.back()) > tolerance) polygon.push_back(p);
    while (polygon.size() > 1 && glm::length(polygon.front() - polygon.back()) <= tolerance) polygon.pop_back();
  }
  if (polygon.size() < 3) return {};
  return polygon;
}

}  // namespace vkvol::slicing
