// Camera: look-at with an orthographic or perspective projection.
//
// Matrices follow Vulkan's clip space (x right, y down, depth 0..1), so image row 0 is the top
// of the picture and `up` points up in it.
#pragma once

#include "vkvol/math.h"
#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol {

enum class Projection { Orthographic, Perspective };

struct Camera {
  Projection projection = Projection::Perspective;
  glm::dvec3 position{0.0, 0.0, 3.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 30.0;     // perspective: vertical field of view
  double ortho_height = 2.0;   // orthographic: height of the view in world units
  double near_plane = 0.0;     // 0: chosen from the volume (see clip_range)
  double far_plane = 0.0;      // 0: chosen from the volume

  bool operator==(const Camera&) const = default;

  // A camera looking along `view_dir` at the box centre, framing the whole box.
  static Camera fit(const Box& box, glm::dvec3 view_dir, Projection projection, double aspect,
                    double fov_y_deg = 30.0);

  // Whether this camera can make an image of `box`, with an error naming the field that cannot:
  // finite vectors, an eye apart from the target, `up` not along the view, fov in (0, 180), a
  // positive ortho height, near < far when both are set, and a framing whose scale relative to
  // the box float arithmetic can carry (view height and eye distance within 10^6 of the box's
  // size in either direction).
  Result<void> validate(const Box& box) const;

  glm::dvec3 view_dir() const { return glm::normalize(target - position); }
  glm::dmat4 view_matrix() const;
  glm::dmat4 projection_matrix(double aspect, double near_plane, double far_plane) const;
};

// Near/far planes used for rendering: the camera's own if set, else fitted to the box so every
// point of it in front of the eye is kept (slices behind the eye or before near are clipped).
// The fitted perspective near plane is conservative for any image aspect up to 4:1.
struct ClipRange {
  double near_plane, far_plane;
};
ClipRange clip_range(const Camera& camera, const Box& box);

// view_proj and its inverse for an image of the given aspect, with the clip range applied.
struct CameraMatrices {
  glm::dmat4 view, projection, view_proj, inv_view_proj;
  ClipRange clip;
};
CameraMatrices camera_matrices(const Camera& camera, const Box& box, double aspect);

}  // namespace vkvol
