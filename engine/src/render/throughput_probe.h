// The throughput ceiling: the view-aligned slice draws with reduced fragment shaders (none or one
// volume fetch), so the bench can state how close a technique runs to what the device can shade.
#pragma once

#include <map>
#include <utility>

#include "render/frame.h"
#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/pipeline.h"
#include "vkvol/engine.h"

namespace vkvol::render {

class ThroughputProbe {
 public:
  static Result<ThroughputProbe> create(vk::Context& ctx);

  // Clears the eye buffer and composites every slice of the whole box into it. Reads the volume
  // (SampledFragment). Enters: eye buffer in any use; leaves: ColorAttachment.
  Result<void> record(Frame& frame, ProbeShader shader);

 private:
  Result<VkPipeline> pipeline_for(vk::Context& ctx, VkFormat format, ProbeShader shader);

  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets descriptors_;
  vk::Unique<VkPipelineLayout> layout_;
  std::map<std::pair<VkFormat, ProbeShader>, vk::Unique<VkPipeline>> pipelines_;
  vk::Buffer params_;
  vk::Buffer vertices_;
};

}  // namespace vkvol::render
