#include "slicing/fragment_count.h"

#include <cmath>

namespace vkvol::slicing {

double projected_pixels(std::span<const glm::vec3> triangles, const glm::dmat4& view_proj, int width, int height) {
  double area = 0.0;
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    glm::dvec2 p[3];
    bool behind = false;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec4 c = view_proj * glm::dvec4(glm::dvec3(triangles[t + k]), 1.0);
      if (!(c.w > 0.0)) behind = true;
      p[k] = glm::dvec2(c.x / c.w, c.y / c.w);
    }
    if (behind) continue;
    // NDC → pixels, clipped to the viewport by clamping: exact for triangles inside it, an upper
    // bound's approximation for ones crossing it (slices usually lie inside the image).
    for (auto& q : p) q = glm::clamp((q * 0.5 + 0.5) * glm::dvec2(width, height), glm::dvec2(0.0),
                                     glm::dvec2(width, height));
    area += 0.5 * std::abs((p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y));
  }
  return area;
}

}  // namespace vkvol::slicing
