// The pixels a box covers on screen: the bounding rectangle of its projected corners, grown by a
// margin in pixels, clamped to the image. Used for the saturation pass of early termination
// (the eye's view of the drawn box) and the light passes of translucency (the light's).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>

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

}  // namespace vkvol::slicing
