// Early ray termination (docs/MODEL.md): where the eye buffer composites front to back, every few
// eye passes a saturation pass marks the pixels whose alpha reached the threshold in the eye
// target's stencil mask, and the eye pipelines (built with the mask's format) reject their
// fragments in the early fragment tests, so the slice shader does not run for them. The schedule
// (interval, threshold, rectangle) is the frame plan's.
#pragma once

#include "plan/frame_plan.h"
#include "render/frame.h"
#include "vk/barriers.h"

namespace vkvol::render {

// One frame's termination schedule; inactive (every call a no-op) unless the plan has one.
class EarlyTermination {
 public:
  // Makes the eye target's mask on first use.
  static Result<EarlyTermination> start(Frame& frame, const plan::FramePlan& plan);
  int interval() const { return interval_; }

  bool active() const { return eye_ != nullptr; }
  // The stencil format the eye pipelines must be built with; UNDEFINED when inactive.
  VkFormat mask_format() const { return eye_ ? eye_->termination_mask().format() : VK_FORMAT_UNDEFINED; }
  // Attach to every eye scope (cleared with the eye buffer); null when inactive.
  const vk::Image* mask() const { return eye_ ? &eye_->termination_mask() : nullptr; }
  // Adds the mask's transition to StencilAttachment to the batch before an eye scope.
  void to_eye_pass(vk::BarrierBatch& batch) const {
    if (eye_) batch.transition(eye_->termination_mask(), vk::ImageUse::StencilAttachment);
  }
  // After an eye pass that drew: every interval()-th one is followed by a
  // saturation pass, unless no eye pass follows (`more` false). Leaves the eye buffer in
  // SampledFragment when it ran: the next eye pass transitions it back.
  void after_eye_pass(VkCommandBuffer cmd, bool more);
  // The saturation pass now (view-aligned: after each chunk of slices). Enters and leaves as
  // EyeTarget::record_saturation.
  void mark_saturated(VkCommandBuffer cmd) {
    if (eye_) eye_->record_saturation(cmd, threshold_, footprint_);
  }

 private:
  EyeTarget* eye_ = nullptr;
  float threshold_ = 1.0f;
  VkRect2D footprint_{};
  int interval_ = 1, since_ = 0;
};

}  // namespace vkvol::render
