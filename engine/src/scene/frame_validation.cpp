#include "scene/frame_validation.h"

#include <cmath>
#include <string>

namespace vkvol {
namespace {

bool finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

}  // namespace

Result<void> validate_frame(const Box& box, const TransferFunction& tf, const Camera& camera,
                            std::span<const Light> lights, const RenderSettings& settings) {
  VKVOL_TRY(settings.validate());
  VKVOL_TRY(tf.validate());
  VKVOL_TRY(camera.validate(box));
  for (std::size_t i = 0; i < lights.size(); ++i)
    if (auto r = lights[i].validate(); !r.ok()) {
      // "light: intensity ..." becomes "lights[0].intensity ...", the key as a scene spells it.
      std::string what = r.error().message;
      if (what.rfind("light: ", 0) == 0) what = what.substr(7);
      return make_error(r.error().code, "lights[" + std::to_string(i) + "]." + what);
    }
  const CameraMatrices m = camera_matrices(camera, box, double(settings.width) / double(settings.height));
  if (!finite(m.view_proj) || !finite(m.inv_view_proj))
    return make_error(ErrorCode::InvalidArgument, "camera: the view gives a singular view-projection matrix");
  return {};
}

}  // namespace vkvol
