// Plane/box intersection (Real-Time Volume Graphics, ch. 3.5): intersect the 12 box edges with
// the plane, merge duplicates, sort into a convex polygon. Pure CPU geometry, no Vulkan.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "vkvol/volume.h"

namespace vkvol::slicing {

// Polygon where the plane {p : dot(normal, p) = offset} cuts the box. Vertices are ordered
// counter-clockwise seen from the side `normal` points to (i.e. CCW about the normal).
// Returns fewer than 3 vertices (usually none) when the plane misses the box or touches it in a
// point or an edge only. Duplicates closer than 1e-9 × box diagonal are merged. `normal` need not
// be unit length but must be non-zero.
std::vector<glm::dvec3> intersect_plane_box(const Box& box, glm::dvec3 normal, double offset);

// Area of a planar polygon (any orientation).
double polygon_area(const std::vector<glm::dvec3>& polygon);

}  // namespace vkvol::slicing
