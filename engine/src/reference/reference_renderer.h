// Internal entry points of the CPU reference renderer, for tests that need its double-precision
// result before the conversion to the float Image.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "vkvol/reference.h"

namespace vkvol::reference {

// Premultiplied RGBA composited over the background, row 0 at the top, in double.
struct DoubleImage {
  int width = 0, height = 0;
  std::vector<glm::dvec4> pixels;  // width*height
  glm::dvec4 at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + x]; }
};

// Same inputs, checks and result as render_reference, without rounding to float.
Result<DoubleImage> render_reference_double(const Volume& volume, const TransferFunction& tf,
                                            const Camera& camera, std::span<const Light> lights,
                                            const RenderSettings& settings, const ReferenceOptions& options = {});
inline Result<DoubleImage> render_reference_double(const Volume& volume, const TransferFunction& tf,
                                                   const Camera& camera, const RenderSettings& settings,
                                                   const ReferenceOptions& options = {}) {
  return render_reference_double(volume, tf, camera, {}, settings, options);
}

}  // namespace vkvol::reference
