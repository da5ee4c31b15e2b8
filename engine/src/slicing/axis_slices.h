// Axis-aligned slice plan (Real-Time Volume Graphics ch. 3.2): one of three stacks of voxel planes,
// chosen by the view direction, drawn back to front. Plain CPU data computed before recording.
#pragma once

#include <glm/glm.hpp>

#include <span>
#include <vector>

#include "slicing/slice_region.h"
#include "vkvol/render_settings.h"

#include "vkvol/volume.h"

namespace vkvol::slicing {

// Stack for a view direction in volume space (world axes: the volume box is axis-aligned): the
// axis of the largest |component|, 0 = x, 1 = y, 2 = z. Components equal to within 1e-9 relative
// count as ties so 45° views made with sin/cos choose the same stack as exact ones; ties prefer
// x over y over z. A zero or non-finite direction gives z.
int choose_stack_axis(glm::dvec3 view_dir);

struct AxisSlice {
  int layer = 0;                 // voxel plane index along the stack axis = array layer
  double position_world = 0.0;   // the plane's coordinate along the axis
  double thickness_world = 0.0;  // slab it stands for: stride·spacing, halved where the box ends
};

struct AxisSlicePlan {
  int axis = 2;                  // stack axis (0 x, 1 y, 2 z)
  int stride = 1;                // every stride-th voxel plane is drawn
  double spacing_world = 0.0;    // stride · voxel spacing along the axis
  std::vector<AxisSlice> slices; // back to front along view_dir
};

// Slices on the voxel planes of the stack for `view_dir` (the central view axis under
// perspective). Rule for the count: with `sample_distance_world > 0` the stride is the nearest
// whole number of voxel spacings to it; otherwise the largest stride that still gives at least
// `slices` planes (every plane when the stack has fewer). The drawn planes are centred in the
// stack, and each stands for the slab of width stride·spacing around it, clipped to the box, so
// the slabs tile the box exactly. `dims` are the volume's samples per axis; an axis with one
// sample has no depth and gives no slices.
AxisSlicePlan plan_axis_slices(const Box& box, glm::ivec3 dims, glm::dvec3 view_dir, int slices,
                               double sample_distance_world);

// Each slice's cross-section of the box, cut to the half-spaces `clips`, as a triangle fan (two
// triangles when nothing is cut), in the plan's order.
SliceTriangles triangulate_axis_slices(const Box& box, const AxisSlicePlan& plan, std::span<const ClipPlane> clips = {});

}  // namespace vkvol::slicing
