// Where slice polygons are drawn: empty-space skipping at brick level. A plane's polygon is its
// cut through the region's box, narrowed, when bricks are given, to the convex hull of its cuts
// through them. Outside that hull the plane crosses only bricks whose samples have σ = 0
// (slicing/data_bounds.h), so fewer fragments are drawn and the image does not change.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "vkvol/render_settings.h"
#include "vkvol/volume.h"

namespace vkvol::slicing {

struct SliceRegion {
  Box box;
  std::span<const Box> bricks;  // the visible set's hull bricks; empty: the whole box
  double brick_size = 0.0;      // the smallest extent of a brick (DataBounds::brick_size_world)
  double grow = 0.0;            // world margin added around the box and every brick
  // Half-spaces every polygon is cut to (the plan's, a slice spacing outside the clip
  // half-spaces): unchanged by grown(), so the light passes stop where the eye passes do.
  std::span<const ClipPlane> clips;

  SliceRegion(const Box& b) : box(b) {}  // NOLINT: a plain box is a region
  SliceRegion(const Box& b, std::span<const Box> hull_bricks, double brick_size_world)
      : box(b), bricks(hull_bricks), brick_size(brick_size_world) {}
  SliceRegion grown(double margin) const;
};

// All slices' polygons as one triangle list, with each slice's range of vertices.
struct SliceTriangles {
  std::vector<glm::vec3> vertices;
  std::vector<std::uint32_t> first, count;  // per slice, in plan order
};

// The polygons of many parallel planes through one region: bricks are sorted along the normal
// once, so each plane visits only the bricks it can cut.
class PlaneSweep {
 public:
  PlaneSweep(const SliceRegion& region, glm::dvec3 normal);
  // The polygon on {p : dot(normal, p) = offset}, convex and counter-clockwise about the normal;
  // fewer than 3 vertices when nothing is drawn there.
  std::vector<glm::dvec3> polygon(double offset) const;

 private:
  std::vector<glm::dvec3> uncut_polygon(double offset) const;
  struct Brick {
    double center, radius;  // along the normal
    Box box;
  };
  Box box_;
  glm::dvec3 normal_;
  std::span<const ClipPlane> clips_;
  double tolerance_ = 0.0;
  std::vector<Brick> bricks_;  // by increasing center
  double max_radius_ = 0.0;
  bool narrow_ = false;
};

// Slice sets triangulated in this process: each triangulate_planes or triangulate_axis_slices call
// counts one. A test checks that a recorded frame triangulates each of its sets exactly once.
std::uint64_t slice_sets_triangulated();
void count_slice_set_triangulated();

}  // namespace vkvol::slicing
