#include "slicing/view_slices.h"
namespace vkvol::slicing {
SlicePlan plan_view_slices(const Box&, const Camera&, const ClipRange&, int, double) { return {}; }
std::vector<glm::vec3> triangulate_slices(const Box&, const SlicePlan&) { return {}; }
}  // namespace vkvol::slicing
