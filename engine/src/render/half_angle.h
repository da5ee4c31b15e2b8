// Half-angle slicing (Kniss et al., IEEE Vis 2002; Real-Time Volume Graphics ch. 6): volumetric
// shadows from one light by alternating, slice by slice, an eye pass that reads the light buffer
// and a light pass that attenuates it.
#pragma once

#include <map>
#include <tuple>

#include "half_angle_params.h"
#include "render/frame.h"
#include "slicing/half_angle.h"
#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/pipeline.h"

namespace vkvol::render {

VkFormat light_format(Precision precision);

// The per-frame parameters half-angle slicing and translucency share (the eye and light views,
// the slice axis, the light, the texture maps).
gpu::HalfAngleParams half_angle_params(const Frame& frame, const Light& light, glm::dvec3 light_dir,
                                       const slicing::HalfAngleSlicing& plan, const glm::dmat4& light_view_proj);

class HalfAngle {
 public:
  static Result<HalfAngle> create(vk::Context& ctx);

  // Needs exactly one light in frame.lights. Touches: the eye buffer (enters any use, leaves
  // ColorAttachment), the light buffer (owned here; alternates ColorAttachment ↔
  // SampledFragment per slice), volume and table (SampledFragment); with early termination the
  // eye target's mask (cleared; StencilAttachment) and the eye buffer SampledFragment in between.
  Result<void> record(Frame& frame);

  std::uint64_t light_buffer_bytes() const { return light_.memory_size(); }

 private:
  Result<void> ensure_light_buffer(vk::Context& ctx, std::uint32_t width, std::uint32_t height, VkFormat format);
  // mask_format: early termination's stencil (UNDEFINED: none).
  Result<VkPipeline> eye_pipeline(vk::Context& ctx, VkFormat format, vk::Blend blend, VkFormat mask_format);
  Result<VkPipeline> light_pipeline(vk::Context& ctx, VkFormat format);

  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets descriptors_;
  vk::Unique<VkPipelineLayout> layout_;
  std::map<std::tuple<VkFormat, vk::Blend, VkFormat>, vk::Unique<VkPipeline>> eye_pipelines_;
  std::map<VkFormat, vk::Unique<VkPipeline>> light_pipelines_;
  vk::Buffer params_;
  vk::Buffer vertices_;
  vk::Image light_;
};

}  // namespace vkvol::render
