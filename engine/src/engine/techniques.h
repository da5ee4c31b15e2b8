// The techniques, each made on first use (a scene pays only for the pipelines it needs), and the
// pipeline cache they share.
#pragma once

#include <optional>

#include "plan/frame_plan.h"
#include "render/axis_aligned.h"
#include "render/half_angle.h"
#include "render/pipeline_cache.h"
#include "render/translucent.h"
#include "render/view_aligned.h"
#include "vkvol/diagnostics.h"

namespace vkvol {

class Techniques {
 public:
  // Records the plan's technique.
  Result<void> record(vk::Context& ctx, render::Frame& frame, const plan::FramePlan& plan);
  // The throughput probe: a view-aligned plan drawn with a reduced shader.
  Result<void> record_probe(vk::Context& ctx, render::Frame& frame, const plan::FramePlan& plan, ProbeShader shader);
  render::Translucent* translucent() { return translucent_ ? &*translucent_ : nullptr; }
  // Made on first use: a brick's light is loaded into them before its frame records.
  Result<render::HalfAngle*> half_angle(vk::Context& ctx);
  Result<render::Translucent*> translucent(vk::Context& ctx);
  render::PipelineCache& pipelines() { return pipelines_; }

 private:
  render::PipelineCache pipelines_;
  std::optional<render::ViewAligned> view_aligned_;
  std::optional<render::AxisAligned> axis_aligned_;
  std::optional<render::HalfAngle> half_angle_;
  std::optional<render::Translucent> translucent_;
};

}  // namespace vkvol
