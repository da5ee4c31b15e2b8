#include "slicing/plane_box.h"
namespace vkvol::slicing {
std::vector<glm::dvec3> intersect_plane_box(const Box&, glm::dvec3, double) { return {}; }
double polygon_area(const std::vector<glm::dvec3>&) { return 0.0; }
}  // namespace vkvol::slicing
