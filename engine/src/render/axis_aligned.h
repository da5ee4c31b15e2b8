// Axis-aligned slicing (Real-Time Volume Graphics ch. 3.2): the voxel planes of the stack most
// nearly facing the viewer, bilinearly sampled in their own 2D layer and composited back to
// front with premultiplied "over". Emission–absorption only.
#pragma once

#include "plan/frame_plan.h"
#include "render/frame.h"
#include "render/technique_bindings.h"

namespace vkvol::render {

class AxisAligned {
 public:
  static Result<AxisAligned> create(vk::Context& ctx);

  // Clears the eye buffer and composites the plan's slices back to front. Reads the chosen stack
  // of frame.stacks (built before the frame: Engine prepare) and the table (SampledFragment).
  // Enters: eye buffer in any use; leaves: ColorAttachment.
  Result<void> record(Frame& frame, const plan::FramePlan& plan);

 private:
  TechniqueBindings bindings_;
};

}  // namespace vkvol::render
