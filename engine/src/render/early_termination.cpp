#include "render/early_termination.h"

#include <algorithm>
#include <cmath>

namespace vkvol::render {

VkRect2D screen_footprint(const glm::dmat4& view_proj, const Box& box, int width, int height) {
  const VkRect2D all{{0, 0}, {std::uint32_t(width), std::uint32_t(height)}};
  glm::dvec2 lo(1e30), hi(-1e30);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p{(c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y,
                       (c & 4) ? box.max.z : box.min.z};
    const glm::dvec4 clip = view_proj * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0)) return all;
    const glm::dvec2 pixel = (glm::dvec2(clip) / clip.w * 0.5 + 0.5) * glm::dvec2(width, height);
    lo = glm::min(lo, pixel);
    hi = glm::max(hi, pixel);
  }
  // One pixel of margin for rasterization at the edge.
  const auto x0 = int(std::clamp(std::floor(lo.x) - 1.0, 0.0, double(width)));
  const auto y0 = int(std::clamp(std::floor(lo.y) - 1.0, 0.0, double(height)));
  const auto x1 = int(std::clamp(std::ceil(hi.x) + 1.0, 0.0, double(width)));
  const auto y1 = int(std::clamp(std::ceil(hi.y) + 1.0, 0.0, double(height)));
  if (x1 <= x0 || y1 <= y0) return {{0, 0}, {0, 0}};
  return {{x0, y0}, {std::uint32_t(x1 - x0), std::uint32_t(y1 - y0)}};
}

int saturation_interval(Technique technique) { return technique == Technique::ViewAligned ? 16 : 8; }

float termination_threshold(double opacity) {
  float t = float(opacity);
  if (double(t) < opacity) t = std::nextafter(t, 2.0f);
  return t;
}

Result<EarlyTermination> EarlyTermination::start(Frame& frame, const Box& box) {
  EarlyTermination t;
  if (!frame.early_termination) return t;
  VKVOL_TRY(frame.eye.ensure_termination_mask(frame.ctx));
  t.eye_ = &frame.eye;
  t.threshold_ = termination_threshold(frame.settings.termination_opacity);
  t.interval_ = saturation_interval(frame.settings.technique);
  t.footprint_ = screen_footprint(frame.matrices.view_proj, box, frame.settings.width, frame.settings.height);
  return t;
}

void EarlyTermination::after_eye_pass(VkCommandBuffer cmd, bool more) {
  if (!eye_ || ++since_ < interval_ || !more) return;
  since_ = 0;
  mark_saturated(cmd);
}

}  // namespace vkvol::render
