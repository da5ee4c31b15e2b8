// Early ray termination (docs/MODEL.md): where the eye buffer composites front to back, every few
// eye passes a saturation pass marks the pixels whose alpha reached the threshold in the eye
// target's stencil mask, and the eye pipelines (built with the mask's format) reject their
// fragments in the early fragment tests, so the slice shader does not run for them.
#pragma once

#include "render/frame.h"
#include "vk/barriers.h"

namespace vkvol::render {

// Eye passes (drawn slices) between saturation passes, so the passes cost ≲ 5% of a frame. On
// lavapipe at 512² one costs ~0.8 ms: about one view-aligned slice (those are shaded in bulk, one
// draw per chunk) but a third of a half-angle or translucent eye pass (a scope of its own with the
// light fetch). A stopped pixel is shaded at most interval − 1 slices too long. docs/MODEL.md.
int saturation_interval(Technique technique);

// The pixels `box` covers under `view_proj` (all of them when a corner lies behind the eye).
VkRect2D screen_footprint(const glm::dmat4& view_proj, const Box& box, int width, int height);

// The threshold as the shaders compare it: the smallest float ≥ `opacity`, so a stopped pixel's
// alpha is never below the threshold the bound is stated for.
float termination_threshold(double opacity);

// One frame's termination schedule; inactive (every call a no-op) unless the plan turned
// termination on (Frame::early_termination).
class EarlyTermination {
 public:
  // Makes the eye target's mask on first use; `box` bounds every eye-pass fragment.
  static Result<EarlyTermination> start(Frame& frame, const Box& box);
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
