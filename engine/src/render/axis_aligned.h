// Axis-aligned slicing (Real-Time Volume Graphics ch. 3.2): the voxel planes of the stack most
// nearly facing the viewer, bilinearly sampled in their own 2D layer and composited back to
// front with premultiplied "over". Emission–absorption only.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <optional>

#include "render/frame.h"
#include "render/slice_stacks.h"
#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/commands.h"
#include "vk/pipeline.h"

namespace vkvol::render {

class AxisAligned {
 public:
  static Result<AxisAligned> create(vk::Context& ctx);

  // Builds the slice stacks on first use for the current volume (its own submission, before
  // the frame's), plans the slices, clears the eye buffer and composites them back to front.
  // Reads the chosen stack and the table (SampledFragment); the volume texture goes through
  // TransferSrc only while the stacks are built and is back in SampledFragment before any of
  // the frame's commands. Enters: eye buffer in any use; leaves: ColorAttachment.
  Result<void> record(Frame& frame);

  // Drops the stacks (the volume is being replaced); the next record() rebuilds them.
  void release_stacks() { stacks_.reset(); }
  // Texel bytes of the stacks when built, else 0.
  std::uint64_t stack_bytes() const { return stacks_ ? stacks_->bytes() : 0; }

 private:
  Result<VkPipeline> pipeline_for(vk::Context& ctx, VkFormat format);

  vk::Commands build_commands_;  // the frame's command buffer is recording while stacks build
  std::optional<SliceStacks> stacks_;
  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets descriptors_;
  vk::Unique<VkPipelineLayout> layout_;
  std::map<VkFormat, vk::Unique<VkPipeline>> pipelines_;
  vk::Buffer params_;
  vk::Buffer vertices_;
};

}  // namespace vkvol::render
