// Half-angle slicing (Kniss et al., IEEE Vis 2002; Real-Time Volume Graphics ch. 6): volumetric
// shadows from one light by alternating, slice by slice, an eye pass that reads the light buffer
// and a light pass that attenuates it.
#pragma once

#include <span>
#include <vector>

#include "half_angle_params.h"
#include "plan/frame_plan.h"
#include "render/frame.h"
#include "render/technique_bindings.h"
#include "vkvol/bricks.h"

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

  // A brick of a larger volume (vkvol/bricks.h): the light transmittance that reached it, one
  // value per texel of the plan's light buffer, which the next record() starts from instead of
  // "fully lit". Leaves the light buffer ColorAttachment.
  Result<void> preload_light(vk::Context& ctx, vk::Commands& commands, const plan::ResourceNeed& light_buffer,
                             std::span<const float> transmittance);
  // The light buffer as transmittance (after a light-only brick frame: the brick's map).
  Result<std::vector<float>> read_transmittance(vk::Context& ctx, vk::Commands& commands);
  // A brick's light history (vkvol/bricks.h): the one the last light-only frame recorded, and the
  // one the next eye frame lit from the history reads.
  Result<LightHistory> read_history(vk::Context& ctx, vk::Commands& commands);
  Result<void> set_history(vk::Context& ctx, vk::Commands& commands, const LightHistory& history);

 private:
  Result<void> ensure_history(vk::Context& ctx, VkFormat format, int width, int height, std::size_t slices);
  // The window of the light history (LightHistory: texels and slices; sizes in history_).
  int history_x0_ = 0, history_y0_ = 0, history_first_slice_ = 0;

  TechniqueBindings bindings_;
  vk::Image light_;
  bool preloaded_ = false;
  vk::Image export_;   // one slice's light at the brick's texels, copied into the history
  vk::Image history_;  // a layer per slice (a 1x1 stand-in until a brick's frame needs one)
};

}  // namespace vkvol::render
