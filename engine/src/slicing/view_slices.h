// View-aligned slice plan: planes perpendicular to the camera's view axis through the box, from
// back to front. Plain CPU data computed before any recording.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "slicing/slice_region.h"
#include "vkvol/camera.h"
#include "vkvol/volume.h"

namespace vkvol::slicing {

struct SlicePlan {
  glm::dvec3 axis{0, 0, 1};        // unit view axis (camera looks along it)
  glm::dvec3 eye{0.0};             // depth is measured as dot(p - eye, axis)
  double spacing_world = 0.0;      // distance between consecutive planes along `axis`
  std::vector<double> depths;      // plane depths, back to front (decreasing)
};

// Slices across the box's depth range along the view axis, clipped to [near, far]. With
// `sample_distance_world > 0` the planes sit at integer multiples of it (stable as the camera
// moves); otherwise `slices` planes split the depth range evenly, one at each interval's centre.
// At most RenderSettings::kMaxSlices planes: `slices` is clamped to it, and a sample distance that
// would need more is raised to the smallest integer multiple of itself that fits (spacing_world
// reports the distance used). An empty range (box outside [near, far]) gives no planes.
SlicePlan plan_view_slices(const Box& box, const Camera& camera, const ClipRange& clip, int slices,
                           double sample_distance_world);

// Triangle list (world positions) of every slice's polygon in `region`, in the plan's
// back-to-front order; each polygon is a fan, wound counter-clockwise about the view axis.
std::vector<glm::vec3> triangulate_slices(const SliceRegion& region, const SlicePlan& plan);

}  // namespace vkvol::slicing
