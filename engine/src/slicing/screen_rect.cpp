#include "slicing/screen_rect.h"

#include <algorithm>
#include <cmath>

namespace vkvol::slicing {

PixelRect project_box_rect(const glm::dmat4& view_proj, const Box& box, int width, int height, double margin) {
  glm::dvec3 corners[8];
  for (int c = 0; c < 8; ++c) corners[c] = box.corner(c);
  return project_points_rect(view_proj, corners, width, height, margin);
}

PixelRect project_points_rect(const glm::dmat4& view_proj, std::span<const glm::dvec3> points, int width, int height,
                              double margin) {
  const PixelRect all{0, 0, width, height};
  if (points.empty()) return {};
  glm::dvec2 lo(1e30), hi(-1e30);
  for (const glm::dvec3& p : points) {
    const glm::dvec4 clip = view_proj * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0)) return all;
    const glm::dvec2 pixel = (glm::dvec2(clip) / clip.w * 0.5 + 0.5) * glm::dvec2(width, height);
    lo = glm::min(lo, pixel);
    hi = glm::max(hi, pixel);
  }
  // NaN (a degenerate matrix) clamps to 0 like anything else below the image: no index from it.
  const auto clamp = [](double v, double top) { return std::isnan(v) ? 0.0 : std::clamp(v, 0.0, top); };
  const int x0 = int(clamp(std::floor(lo.x - margin), double(width)));
  const int y0 = int(clamp(std::floor(lo.y - margin), double(height)));
  const int x1 = int(clamp(std::ceil(hi.x + margin), double(width)));
  const int y1 = int(clamp(std::ceil(hi.y + margin), double(height)));
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect bounding_union(const PixelRect& a, const PixelRect& b) {
  if (a.area() <= 0.0) return b;
  if (b.area() <= 0.0) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width), y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect intersection(const PixelRect& a, const PixelRect& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width), y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect grown(const PixelRect& r, int margin) {
  if (r.area() <= 0.0) return r;
  return {r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin};
}

}  // namespace vkvol::slicing
