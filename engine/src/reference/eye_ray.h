// The part of a pixel's eye ray the references integrate: from the near plane (ndc depth 0) to
// the far plane (depth 1) through the pixel centre, exactly the segment the rasterizer keeps, for
// either projection, clipped to the medium region (the box by slabs, then every clip half-space;
// the kept part of a ray is one interval).
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "reference/medium_region.h"

namespace vkvol::reference {

struct EyeSegment {
  glm::dvec3 origin{0.0}, direction{0.0};  // unit direction, into the scene
  double t0 = 0.0, t1 = 0.0;               // the kept interval, t0 < t1
};

inline glm::dvec3 unproject(const glm::dmat4& inv_view_proj, double x, double y, double depth) {
  const glm::dvec4 q = inv_view_proj * glm::dvec4(x, y, depth, 1.0);
  return glm::dvec3(q) / q.w;
}

// Empty when the pixel's ray misses the region.
inline std::optional<EyeSegment> eye_segment(const glm::dmat4& inv_view_proj, const MediumRegion& region, int x,
                                             int y, int width, int height) {
  const double nx = (x + 0.5) / width * 2.0 - 1.0;
  const double ny = (y + 0.5) / height * 2.0 - 1.0;
  const glm::dvec3 p0 = unproject(inv_view_proj, nx, ny, 0.0);
  const glm::dvec3 p1 = unproject(inv_view_proj, nx, ny, 1.0);
  const double length = glm::length(p1 - p0);
  if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
  EyeSegment s{p0, (p1 - p0) / length, 0.0, length};
  const Box& box = region.box;
  for (int a = 0; a < 3; ++a) {
    if (s.direction[a] == 0.0) {
      if (p0[a] < box.min[a] || p0[a] > box.max[a]) return std::nullopt;
      continue;
    }
    double ta = (box.min[a] - p0[a]) / s.direction[a];
    double tb = (box.max[a] - p0[a]) / s.direction[a];
    if (ta > tb) std::swap(ta, tb);
    s.t0 = std::max(s.t0, ta);
    s.t1 = std::min(s.t1, tb);
  }
  for (const ClipPlane& c : region.clips) {
    const double d0 = c.distance(p0), slope = glm::dot(c.normal, s.direction);
    if (slope == 0.0) {
      if (d0 < 0.0) return std::nullopt;
    } else if (slope > 0.0) {
      s.t0 = std::max(s.t0, -d0 / slope);
    } else {
      s.t1 = std::min(s.t1, -d0 / slope);
    }
  }
  if (!(s.t0 < s.t1)) return std::nullopt;
  return s;
}

}  // namespace vkvol::reference
