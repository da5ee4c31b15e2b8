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

std::array<PixelRect, 4> outside(const PixelRect& outer, const PixelRect& inner) {
  const PixelRect in = intersection(outer, inner);
  if (in.area() <= 0.0) return {outer, {}, {}, {}};
  const int outer_right = outer.x + outer.width, outer_top = outer.y + outer.height;
  const int in_right = in.x + in.width, in_top = in.y + in.height;
  const auto rect = [](int x0, int y0, int x1, int y1) {
    return x1 > x0 && y1 > y0 ? PixelRect{x0, y0, x1 - x0, y1 - y0} : PixelRect{};
  };
  return {rect(outer.x, outer.y, outer_right, in.y), rect(outer.x, in_top, outer_right, outer_top),
          rect(outer.x, in.y, in.x, in_top), rect(in_right, in.y, outer_right, in_top)};
}

}  // namespace vkvol::slicing
