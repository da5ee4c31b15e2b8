#include "vkvol/camera.h"
namespace vkvol {
Camera Camera::fit(const Box&, glm::dvec3, Projection, double, double) { return {}; }
glm::dmat4 Camera::view_matrix() const { return glm::dmat4(1.0); }
glm::dmat4 Camera::projection_matrix(double, double, double) const { return glm::dmat4(1.0); }
ClipRange clip_range(const Camera&, const Box&) { return {0.1, 10.0}; }
CameraMatrices camera_matrices(const Camera&, const Box&, double) { return {}; }
}  // namespace vkvol
