#include "render/early_termination.h"

namespace vkvol::render {

Result<EarlyTermination> EarlyTermination::start(Frame& frame, const plan::FramePlan& plan) {
  EarlyTermination t;
  if (!plan.termination) return t;
  VKVOL_TRY(frame.eye.ensure_termination_mask(frame.ctx));
  const plan::TerminationSchedule& s = *plan.termination;
  t.eye_ = &frame.eye;
  t.threshold_ = s.threshold;
  t.interval_ = s.interval;
  t.footprint_ = {{s.footprint.x, s.footprint.y}, {std::uint32_t(s.footprint.width), std::uint32_t(s.footprint.height)}};
  return t;
}

void EarlyTermination::after_eye_pass(VkCommandBuffer cmd, bool more) {
  if (!eye_ || ++since_ < interval_ || !more) return;
  since_ = 0;
  mark_saturated(cmd);
}

}  // namespace vkvol::render
