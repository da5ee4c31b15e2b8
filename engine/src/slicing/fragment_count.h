// Fragments a slice draw produces, estimated as the projected area of its triangles in pixels
// (rasterization covers the pixel centres inside a triangle: the count equals the area up to the
// edges). Used for fragments per second and the fraction of the throughput ceiling.
#pragma once

#include <glm/glm.hpp>

#include <span>

namespace vkvol::slicing {

// Triangles in world space, `view_proj` to clip space, a `width`×`height` viewport. Triangles
// with a vertex behind the eye (w ≤ 0) are skipped: slices through the camera are rare.
double projected_pixels(std::span<const glm::vec3> triangles, const glm::dmat4& view_proj, int width, int height);

}  // namespace vkvol::slicing
