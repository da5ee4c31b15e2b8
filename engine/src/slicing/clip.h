// Clipping slice polygons by half-spaces (crop box faces, clip planes): a convex polygon cut by
// a half-space stays convex, so cutting before triangulation keeps clipped material from being
// drawn at all. (The plan cuts a slice spacing outside the half-spaces; the shaders weight the
// samples in that margin by the part of their slab that is kept: docs/MODEL.md.)
#pragma once

#include <glm/glm.hpp>

#include <span>
#include <vector>

#include "vkvol/render_settings.h"

namespace vkvol::slicing {

// The part of the convex `polygon` inside every half-space (Sutherland–Hodgman, one plane at a
// time), its winding kept. Vertices within `tolerance` of a plane count as on it, so planes
// through a polygon's corners or along its edges add no slivers; fewer than 3 vertices when
// nothing is left.
std::vector<glm::dvec3> clip_polygon(std::vector<glm::dvec3> polygon, std::span<const ClipPlane> keep, double tolerance);

}  // namespace vkvol::slicing
