#include "slicing/view_slices.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slicing/plane_box.h"
#include "vkvol/render_settings.h"

namespace vkvol::slicing {

SlicePlan plan_view_slices(const Box& box, const Camera& camera, const ClipRange& clip, int slices,
                           double sample_distance_world) {
  SlicePlan plan;
  plan.eye = camera.position;
  const glm::dvec3 axis = camera.view_dir();
  if (!std::isfinite(axis.x) || !std::isfinite(axis.y) || !std::isfinite(axis.z)) return plan;
  plan.axis = axis;

  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (int c = 0; c < 8; ++c) {
    const double z = glm::dot(box.corner(c) - plan.eye, axis);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  const double lo = std::max(zmin, clip.near_plane);
  const double hi = std::min(zmax, clip.far_plane);
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return plan;

  constexpr int kMax = RenderSettings::kMaxSlices;
  if (sample_distance_world > 0.0 && std::isfinite(sample_distance_world)) {
    // Planes at k·d strictly inside (lo, hi): a plane on the range's end would only touch the
    // box in a face, edge or corner. Counts are computed in double so absurd ratios cannot
    // overflow; beyond kMaxSlices the spacing grows to the smallest multiple m·d that fits, which
    // keeps the planes anchored to multiples of d and still covers the whole range.
    const double d0 = sample_distance_world;
    auto plane_count = [&](double d) { return std::ceil(hi / d) - std::floor(lo / d) - 1.0; };
    double d = d0;
    double count = plane_count(d);
    if (!std::isfinite(count)) return plan;
    if (count > kMax) {
      double m = std::ceil(count / kMax);
      while (plane_count(d0 * m) > kMax) m += 1.0;  // one or two rounds at most
      d = d0 * m;
      count = plane_count(d);
    }
    plan.spacing_world = d;
    if (!(count >= 1.0)) return plan;
    const double k_hi = std::ceil(hi / d) - 1.0;
    plan.depths.reserve(std::size_t(count));
    for (int i = 0; i < int(count); ++i) plan.depths.push_back((k_hi - i) * d);
    return plan;
  }

  if (slices <= 0) return plan;
  const int n = std::min(slices, kMax);
  plan.spacing_world = (hi - lo) / n;
  plan.depths.reserve(std::size_t(n));
  for (int i = n - 1; i >= 0; --i) plan.depths.push_back(lo + (i + 0.5) * plan.spacing_world);
  return plan;
}

std::vector<glm::vec3> triangulate_slices(const SliceRegion& region, const SlicePlan& plan) {
  std::vector<glm::vec3> triangles;
  const double eye_offset = glm::dot(plan.axis, plan.eye);
  const PlaneSweep sweep(region, plan.axis);
  for (double depth : plan.depths) {
    const std::vector<glm::dvec3> poly = sweep.polygon(eye_offset + depth);
    // Fan from vertex 0; the polygon is convex and CCW about the view axis.
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
      triangles.emplace_back(poly[0]);
      triangles.emplace_back(poly[i]);
      triangles.emplace_back(poly[i + 1]);
    }
  }
  return triangles;
}

}  // namespace vkvol::slicing
