#include "vkvol/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace vkvol {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFitMargin = 1.02;  // the bounding sphere fills 98% of the tighter half-angle
// clip_range knows no aspect; its perspective near plane is safe for images up to this wide.
constexpr double kMaxClipAspect = 4.0;

double radians(double deg) { return deg * (kPi / 180.0); }

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Camera Camera::fit(const Box& box, glm::dvec3 view_dir, Projection projection, double aspect,
                   double fov_y_deg) {
  Camera cam;
  cam.projection = projection;
  glm::dvec3 dir = glm::length(view_dir) > 0.0 ? glm::normalize(view_dir) : glm::dvec3(0, 0, -1);
  if (!finite(dir)) dir = glm::dvec3(0, 0, -1);
  if (!(aspect > 0.0) || !std::isfinite(aspect)) aspect = 1.0;
  if (!(fov_y_deg > 0.0 && fov_y_deg < 180.0)) fov_y_deg = 30.0;

  const double r0 = 0.5 * box.diagonal();
  const double r = (r0 > 0.0 && std::isfinite(r0)) ? r0 : 1.0;
  cam.target = box.center();
  // Within ~1° of vertical, world y cannot be `up`; z·sign(dir.y) is what y projects to for a
  // camera looking towards -z that tilts down (or up) to the vertical, so the picture continues.
  if (std::abs(dir.y) > std::cos(radians(1.0)))
    cam.up = glm::dvec3(0.0, 0.0, dir.y > 0.0 ? 1.0 : -1.0);
  else
    cam.up = glm::dvec3(0.0, 1.0, 0.0);

  if (projection == Projection::Perspective) {
    cam.fov_y_deg = fov_y_deg;
    // A sphere of radius r fits a cone of half-angle θ from distance r / sin θ; the tighter of
    // the vertical and horizontal half-angles decides.
    const double tan_v = std::tan(radians(0.5 * fov_y_deg));
    const double half = std::min(std::atan(tan_v), std::atan(tan_v * aspect));
    const double distance = kFitMargin * r / std::sin(half);
    cam.position = cam.target - dir * distance;
  } else {
    cam.fov_y_deg = fov_y_deg;
    cam.ortho_height = kFitMargin * 2.0 * r * std::max(1.0, 1.0 / aspect);
    cam.position = cam.target - dir * (2.0 * r);
  }
  return cam;
}

Result<void> Camera::validate(const Box& box) const {
  const auto bad = [](const std::string& m) { return make_error(ErrorCode::InvalidArgument, "camera: " + m); };
  const auto text = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  if (projection != Projection::Perspective && projection != Projection::Orthographic)
    return bad("projection has an unknown value");
  if (!finite(position)) return bad("position must be finite");
  if (!finite(target)) return bad("target must be finite");
  if (!finite(up) || !(glm::length(up) > 0.0)) return bad("up must be a finite, non-zero vector");
  const glm::dvec3 view = target - position;
  if (!(glm::length(view) > 0.0) || !std::isfinite(glm::length(view))) return bad("position and target must differ");
  if (glm::length(glm::cross(glm::normalize(view), glm::normalize(up))) < 1e-9)
    return bad("up must not be parallel to the view direction");
  if (!(fov_y_deg > 0.0 && fov_y_deg < 180.0)) return bad("fov_deg must be in (0, 180) (got " + text(fov_y_deg) + ")");
  if (!std::isfinite(near_plane) || near_plane < 0.0) return bad("near must be finite and >= 0");
  if (!std::isfinite(far_plane) || far_plane < 0.0) return bad("far must be finite and >= 0");
  if (near_plane > 0.0 && far_plane > 0.0 && !(far_plane > near_plane)) return bad("far must be greater than near");
  const double size = box.diagonal() > 0.0 && std::isfinite(box.diagonal()) ? box.diagonal() : 1.0;
  constexpr double kScaleRange = 1e6;
  if (projection == Projection::Orthographic) {
    if (!(ortho_height > 0.0) || !std::isfinite(ortho_height))
      return bad("ortho_height must be finite and > 0 (got " + text(ortho_height) + ")");
    if (ortho_height > kScaleRange * size || ortho_height < size / kScaleRange)
      return bad("ortho_height " + text(ortho_height) + " is out of range for a volume of size " + text(size) +
                 " (must be within [" + text(size / kScaleRange) + ", " + text(size * kScaleRange) + "])");
  }
  const double distance = glm::length(box.center() - position);
  if (distance > kScaleRange * size)
    return bad("the eye is " + text(distance) + " from a volume of size " + text(size) + " (at most " +
               text(kScaleRange * size) + ")");
  return {};
}

glm::dmat4 Camera::view_matrix() const { return glm::lookAt(position, target, up); }

// The depth-0..1 forms by name, so the library does not depend on how GLM is configured (and does
// not configure it for the application).
glm::dmat4 Camera::projection_matrix(double aspect, double near_p, double far_p) const {
  glm::dmat4 p;
  if (projection == Projection::Perspective) {
    p = glm::perspectiveRH_ZO(radians(fov_y_deg), aspect, near_p, far_p);
  } else {
    const double h = 0.5 * ortho_height, w = h * aspect;
    p = glm::orthoRH_ZO(-w, w, -h, h, near_p, far_p);
  }
  p[1][1] = -p[1][1];  // Vulkan's y points down: row 0 of the image is the top
  return p;
}

ClipRange clip_range(const Camera& camera, const Box& box) {
  const glm::dvec3 eye = camera.position;
  const glm::dvec3 axis = camera.view_dir();
  const double diag0 = box.diagonal();
  const double scale = (diag0 > 0.0 && std::isfinite(diag0)) ? diag0 : 1.0;

  // Depth is linear over the box, so its extremes are at corners.
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (int c = 0; c < 8; ++c) {
    const double z = glm::dot(box.corner(c) - eye, axis);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  if (!std::isfinite(zmin) || !std::isfinite(zmax)) {
    zmin = 0.0;
    zmax = scale;
  }

  double far_p = zmax + 0.01 * std::abs(zmax) + 1e-6 * scale;
  double near_p;
  if (camera.projection == Projection::Perspective) {
    const glm::dvec3 nearest = glm::clamp(eye, box.min, box.max);
    const double dist = glm::length(eye - nearest);
    if (!(dist > 0.0)) {
      near_p = 1e-3 * scale;  // eye inside the box (or on it)
    } else {
      // Every box point is at least `dist` from the eye, and a point inside the frustum at
      // distance ρ has depth ≥ ρ·cos φ, φ the angle of the frustum's corner ray. When the whole
      // box is in front, its nearest corner depth bounds all of it too; either bound is safe.
      const double tan_v = std::tan(radians(0.5 * camera.fov_y_deg));
      const double tan_corner_sq = tan_v * tan_v * (1.0 + kMaxClipAspect * kMaxClipAspect);
      const double cos_corner = 1.0 / std::sqrt(1.0 + tan_corner_sq);
      near_p = std::max({0.99 * zmin, 0.99 * dist * cos_corner, 1e-4 * scale});
    }
  } else {
    near_p = std::max(zmin - 1e-3 * scale, 0.0);
  }

  if (camera.near_plane > 0.0 && std::isfinite(camera.near_plane)) near_p = camera.near_plane;
  if (camera.far_plane > 0.0 && std::isfinite(camera.far_plane)) far_p = camera.far_plane;
  if (!(near_p < far_p)) {
    // Nothing of the box lies in the range (or the caller's planes are inverted): keep a valid,
    // thin range so matrices stay finite; the slice plan then comes out empty.
    if (camera.far_plane > 0.0 && !(camera.near_plane > 0.0))
      near_p = far_p * 1e-3;
    else
      far_p = near_p + std::max(near_p, 1e-6 * scale);
  }
  return {near_p, far_p};
}

CameraMatrices camera_matrices(const Camera& camera, const Box& box, double aspect) {
  CameraMatrices m;
  m.clip = clip_range(camera, box);
  m.view = camera.view_matrix();
  m.projection = camera.projection_matrix(aspect, m.clip.near_plane, m.clip.far_plane);
  m.view_proj = m.projection * m.view;
  m.inv_view_proj = glm::inverse(m.view_proj);
  return m;
}

}  // namespace vkvol
