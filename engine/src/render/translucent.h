// Translucency (Kniss et al., IEEE Vis 2002): half-angle slicing with a chromatic, blurred
// indirect light term and surface/volume shading mixed by gradient magnitude. Two light buffers
// ping-pong: the light pass for slice i reads `cur` (five taps, for the blur) and writes `next`.
// They hold the attenuation 1 − T, which keeps faint attenuation exact in half floats.
#pragma once

#include "plan/frame_plan.h"
#include "render/frame.h"
#include "render/technique_bindings.h"
#include "vk/commands.h"
#include "vkvol/bricks.h"

namespace vkvol::render {

class Translucent {
 public:
  static Result<Translucent> create(vk::Context& ctx);

  // Touches: the eye buffer (enters any use, leaves ColorAttachment), the two light buffers
  // (owned; cur: SampledFragment for both passes, next: ColorAttachment, swapped each slice),
  // volume, tables and gradient (SampledFragment); with early termination the eye target's mask
  // (cleared; StencilAttachment) and the eye buffer SampledFragment in between. Reads the
  // frame's indirect table, and its gradient when the plan shades surfaces.
  Result<void> record(Frame& frame, const plan::FramePlan& plan);

  // The light buffer after the last light pass (diagnostics and tests): (T_i rgb, T_d), or
  // (φ_m rgb, T_d) with the physical model.
  Result<Image> read_light_buffer(vk::Context& ctx, vk::Commands& commands);

  // A brick's frames (vkvol/bricks.h): the light samples kept on the device, the table
  // coordinate of every light-pass sample. A brick's light-only frame writes its own into them
  // (a frame that finds none of its size starts from zeros); its other frames read them.
  Result<LightSamples> read_samples(vk::Context& ctx, vk::Commands& commands);
  Result<void> set_samples(vk::Context& ctx, vk::Commands& commands, const LightSamples& samples);
  void clear_samples() { samples_ = vk::Image(); }

 private:
  // Makes samples_ width x height x layers (kept when it is); `fresh` when it was made.
  Result<void> ensure_samples(vk::Context& ctx, int width, int height, int layers, bool& fresh);
  // A brick's light-only frame: its light samples into samples_, slice after slice.
  Result<void> record_samples(Frame& frame, const plan::FramePlan& plan, VkPipelineLayout layout,
                              const VkSpecializationInfo* specialization, VkDescriptorSet set);

  TechniqueBindings bindings_;  // sets[k] samples light_[k] as `cur`
  vk::Image light_[2];
  vk::Image samples_;  // a brick's light samples (R32F, a layer per slice), or a 1 x 1 x 2 stand-in
  vk::Image samples_scratch_;  // one slice's, drawn then copied into samples_
  int last_written_ = 0;
  bool last_physical_ = false;  // the buffers hold φ_m in rgb (the physical model), not 1 − T_i
};

}  // namespace vkvol::render
