// Translucency (Kniss et al., IEEE Vis 2002): half-angle slicing with a chromatic, blurred
// indirect light term and surface/volume shading mixed by gradient magnitude. Two light buffers
// ping-pong: the light pass for slice i reads `cur` (five taps, for the blur) and writes `next`.
// They hold the attenuation 1 − T, which keeps faint attenuation exact in half floats.
#pragma once

#include "plan/frame_plan.h"
#include "render/frame.h"
#include "render/technique_bindings.h"
#include "vk/commands.h"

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

 private:
  TechniqueBindings bindings_;  // sets[k] samples light_[k] as `cur`
  vk::Image light_[2];
  int last_written_ = 0;
  bool last_physical_ = false;  // the buffers hold φ_m in rgb (the physical model), not 1 − T_i
};

}  // namespace vkvol::render
