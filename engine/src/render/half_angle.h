// Half-angle slicing (Kniss et al., IEEE Vis 2002; Real-Time Volume Graphics ch. 6): volumetric
// shadows from one light by alternating, slice by slice, an eye pass that reads the light buffer
// and a light pass that attenuates it.
#pragma once

#include "half_angle_params.h"
#include "plan/frame_plan.h"
#include "render/frame.h"
#include "render/technique_bindings.h"

namespace vkvol::render {

// The per-frame parameters half-angle slicing and translucency share (the eye and light views,
// the slice axis, the light, the texture maps).
Result<gpu::HalfAngleParams> half_angle_params(const Frame& frame, const plan::FramePlan& plan);

class HalfAngle {
 public:
  static Result<HalfAngle> create(vk::Context& ctx);

  // Touches: the eye buffer (enters any use, leaves ColorAttachment), the light buffer (owned
  // here; alternates ColorAttachment ↔ SampledFragment per slice), volume and table
  // (SampledFragment); with early termination the eye target's mask (cleared;
  // StencilAttachment) and the eye buffer SampledFragment in between.
  Result<void> record(Frame& frame, const plan::FramePlan& plan);

 private:
  TechniqueBindings bindings_;
  vk::Image light_;
};

}  // namespace vkvol::render
