#include "slicing/half_angle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slicing/plane_box.h"
#include "vkvol/render_settings.h"

namespace vkvol::slicing {
namespace {

// [min, max] of dot(axis, p) over the box.
glm::dvec2 box_range(const Box& box, glm::dvec3 axis) {
  glm::dvec2 r(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  for (int c = 0; c < 8; ++c) {
    const double o = glm::dot(axis, box.corner(c));
    r.x = std::min(r.x, o);
    r.y = std::max(r.y, o);
  }
  return r;
}

}  // namespace

HalfAngleSlicing plan_half_angle_slices(const Box& box, glm::dvec3 view_dir, glm::dvec3 light_dir, int slices,
                                        double sample_distance_world) {
  HalfAngleSlicing plan;
  const glm::dvec3 v = glm::normalize(view_dir), l = glm::normalize(light_dir);
  plan.eye_front_to_back = glm::dot(v, l) >= 0.0;
  // l ± v vanishes only for l = ∓v, which the chosen sign excludes: |l ± v| ≥ √2.
  plan.axis = glm::normalize(plan.eye_front_to_back ? l + v : l - v);

  const glm::dvec2 view_range = box_range(box, v);
  double view_step = sample_distance_world;
  if (!(view_step > 0.0)) view_step = (view_range.y - view_range.x) / std::max(slices, 1);
  double d = view_step * std::abs(glm::dot(plan.axis, v));
  const glm::dvec2 range = box_range(box, plan.axis);
  if (!(d > 0.0) || !std::isfinite(d) || !(range.y > range.x)) return plan;

  // Planes at k·d strictly inside the range, anchored so the camera can move without the
  // planes swimming; beyond kMaxSlices the spacing grows to a multiple of d that fits.
  auto count_for = [&](double step) { return std::ceil(range.y / step) - std::floor(range.x / step) - 1.0; };
  double count = count_for(d);
  if (count > RenderSettings::kMaxSlices) {
    const double base = d;
    double m = std::ceil(count / RenderSettings::kMaxSlices);
    while (count_for(base * m) > RenderSettings::kMaxSlices) m += 1.0;
    d = base * m;
    count = count_for(d);
  }
  plan.spacing_world = d;
  const double k0 = std::floor(range.x / d) + 1.0;
  for (int i = 0; i < int(count); ++i) plan.offsets.push_back((k0 + i) * d);
  return plan;
}

glm::dvec3 light_travel_direction(const Light& light, const Box& box) {
  if (light.type == LightType::Directional) return glm::normalize(light.direction);
  const glm::dvec3 to_centre = box.center() - light.position;
  const double len = glm::length(to_centre);
  // A point light at the very centre has no preferred direction: any axis will do.
  return len > 1e-12 * box.diagonal() ? to_centre / len : glm::dvec3(0.0, -1.0, 0.0);
}

CameraMatrices light_matrices(const Light& light, const Box& box) {
  const glm::dvec3 c = box.center();
  const double r = std::max(0.5 * box.diagonal(), 1e-12);
  const glm::dvec3 dir = light_travel_direction(light, box);
  Camera cam;
  cam.up = std::abs(dir.y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  if (light.type == LightType::Directional) {
    cam.projection = Projection::Orthographic;
    cam.position = c - dir * (2.0 * r);
    cam.target = c;
    cam.ortho_height = 2.0 * r * 1.01;
    cam.near_plane = 0.5 * r;
    cam.far_plane = 3.5 * r;
  } else {
    cam.projection = Projection::Perspective;
    cam.position = light.position;
    cam.target = light.position + dir;
    const double dist = glm::length(c - light.position);
    const double half_angle_deg = dist > r * 1.0001 ? glm::degrees(std::asin(r / dist)) * 1.02 : 80.0;
    cam.fov_y_deg = std::min(2.0 * half_angle_deg, 160.0);
    cam.near_plane = std::max(dist - r, 1e-4 * r);
    cam.far_plane = dist + r * 1.01;
  }
  return camera_matrices(cam, box, 1.0);
}

SliceTriangles triangulate_planes(const SliceRegion& region, glm::dvec3 axis, const std::vector<double>& offsets) {
  count_slice_set_triangulated();
  SliceTriangles out;
  const PlaneSweep sweep(region, axis);
  out.first.reserve(offsets.size());
  out.count.reserve(offsets.size());
  for (double o : offsets) {
    const std::vector<glm::dvec3> poly = sweep.polygon(o);
    out.first.push_back(static_cast<std::uint32_t>(out.vertices.size()));
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
      out.vertices.emplace_back(poly[0]);
      out.vertices.emplace_back(poly[i]);
      out.vertices.emplace_back(poly[i + 1]);
    }
    out.count.push_back(static_cast<std::uint32_t>(out.vertices.size()) - out.first.back());
  }
  return out;
}

}  // namespace vkvol::slicing
