#include "slicing/axis_slices.h"

#include <algorithm>
#include <cmath>

#include "slicing/clip.h"
#include "slicing/slice_region.h"

namespace vkvol::slicing {

int choose_stack_axis(glm::dvec3 view_dir) {
  const glm::dvec3 a = glm::abs(view_dir);
  const double largest = std::max({a.x, a.y, a.z});
  if (!(largest > 0.0) || !std::isfinite(largest)) return 2;
  const double tie = largest * (1.0 - 1e-9);  // first axis within the tie band wins
  if (a.x >= tie) return 0;
  if (a.y >= tie) return 1;
  return 2;
}

AxisSlicePlan plan_axis_slices(const Box& box, glm::ivec3 dims, glm::dvec3 view_dir, int slices,
                               double sample_distance_world) {
  AxisSlicePlan plan;
  plan.axis = choose_stack_axis(view_dir);
  const int a = plan.axis;
  const int n = dims[a];
  const double lo = box.min[a], hi = box.max[a];
  if (n < 2 || !(hi > lo)) return plan;
  const double spacing = (hi - lo) / (n - 1);

  int stride = 1;
  if (sample_distance_world > 0.0 && std::isfinite(sample_distance_world)) {
    stride = int(std::clamp(std::round(sample_distance_world / spacing), 1.0, double(n)));
  } else if (slices > 0) {
    stride = std::max(1, n / slices);  // ceil(n / stride) >= slices
  }
  plan.stride = stride;
  plan.spacing_world = stride * spacing;

  // Centre the drawn planes: the leftover (n - 1) mod stride is split between the two ends, so
  // no end slab is wider than half a stride and the slabs cover [lo, hi].
  const int first = ((n - 1) % stride) / 2;
  const double half = 0.5 * plan.spacing_world;
  std::vector<AxisSlice> planes;
  for (int i = first; i < n; i += stride) {
    AxisSlice s;
    s.layer = i;
    s.position_world = i == n - 1 ? hi : lo + i * spacing;
    s.thickness_world = std::min(s.position_world + half, hi) - std::max(s.position_world - half, lo);
    planes.push_back(s);
  }
  // Back to front: looking towards +axis, the high planes are at the back and are drawn first.
  if (view_dir[a] > 0.0) std::reverse(planes.begin(), planes.end());
  plan.slices = std::move(planes);
  return plan;
}

SliceTriangles triangulate_axis_slices(const Box& box, const AxisSlicePlan& plan, std::span<const ClipPlane> clips) {
  count_slice_set_triangulated();
  SliceTriangles out;
  std::vector<glm::vec3>& triangles = out.vertices;
  triangles.reserve(plan.slices.size() * 6);
  const int a = plan.axis, u = (a + 1) % 3, v = (a + 2) % 3;
  for (const AxisSlice& s : plan.slices) {
    std::vector<glm::dvec3> corner(4);
    for (int c = 0; c < 4; ++c) {
      corner[std::size_t(c)][a] = s.position_world;
      corner[std::size_t(c)][u] = (c == 1 || c == 2) ? box.max[u] : box.min[u];
      corner[std::size_t(c)][v] = (c >= 2) ? box.max[v] : box.min[v];
    }
    if (!clips.empty()) corner = clip_polygon(std::move(corner), clips, 1e-9 * box.diagonal());
    out.first.push_back(std::uint32_t(triangles.size()));
    for (std::size_t i = 1; i + 1 < corner.size(); ++i) {
      triangles.emplace_back(corner[0]);
      triangles.emplace_back(corner[i]);
      triangles.emplace_back(corner[i + 1]);
    }
    out.count.push_back(std::uint32_t(triangles.size()) - out.first.back());
  }
  return out;
}

}  // namespace vkvol::slicing
