// The pixels a box or polygon covers on screen: the bounding rectangle of its projected corners,
// grown by a margin in pixels, clamped to the image. Used for the saturation pass of early
// termination (the eye's view of the drawn box) and the light passes of translucency (the light's
// view of the drawn box, and of each slice).
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <span>

#include "vkvol/volume.h"

namespace vkvol::slicing {

struct PixelRect {
  int x = 0, y = 0;
  int width = 0, height = 0;
  bool operator==(const PixelRect&) const = default;
  double area() const { return double(width) * double(height); }
};

// All of the image when a corner lies behind the eye (w ≤ 0): the box then wraps around it.
// An empty rectangle when the box projects outside the image.
PixelRect project_box_rect(const glm::dmat4& view_proj, const Box& box, int width, int height, double margin);
// The same for any points (a polygon's vertices); empty for no points.
PixelRect project_points_rect(const glm::dmat4& view_proj, std::span<const glm::dvec3> points, int width, int height,
                              double margin);

// The smallest rectangle holding both (an empty one adds nothing).
PixelRect bounding_union(const PixelRect& a, const PixelRect& b);
// Both rectangles' common pixels; empty when they share none.
PixelRect intersection(const PixelRect& a, const PixelRect& b);
// Grown by `margin` pixels on every side (empty stays empty); not clamped.
PixelRect grown(const PixelRect& r, int margin);
// The pixels of `outer` outside `inner`, as four disjoint rectangles (the rows before inner's,
// the rows after, and left and right of inner within its rows), any of them empty; all of outer
// when they do not meet.
std::array<PixelRect, 4> outside(const PixelRect& outer, const PixelRect& inner);

}  // namespace vkvol::slicing
