// View-aligned slicing (Real-Time Volume Graphics ch. 3.5): proxy polygons perpendicular to the
// view axis sample the 3D texture and are composited back to front with premultiplied "over" —
// or, with early ray termination, front to back with "under" in chunks of slices, saturated
// pixels stencilled out between chunks. The throughput probe is the same draw with a reduced
// fragment shader.
#pragma once

#include "plan/frame_plan.h"
#include "render/frame.h"
#include "render/technique_bindings.h"
#include "vkvol/diagnostics.h"

namespace vkvol::render {

class ViewAligned {
 public:
  static Result<ViewAligned> create(vk::Context& ctx);

  // The full shader, or a throughput probe's (which reads no table and never terminates).
  enum class Shader { Full, ProbeTrivial, ProbeFetch };

  // Clears the eye buffer and composites the plan's slices into it. Reads volume and table
  // (SampledFragment). Enters: eye buffer in any use; leaves: ColorAttachment. With early
  // termination also the eye target's mask (cleared; StencilAttachment).
  Result<void> record(Frame& frame, const plan::FramePlan& plan, Shader shader = Shader::Full);

 private:
  TechniqueBindings bindings_;
};

}  // namespace vkvol::render
