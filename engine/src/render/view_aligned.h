// View-aligned slicing (Real-Time Volume Graphics ch. 3.5): proxy polygons perpendicular to the
// view axis sample the 3D texture and are composited back to front with premultiplied "over".
#pragma once

#include <glm/glm.hpp>

#include <map>
#include <span>

#include "render/eye_target.h"
#include "render/transfer_texture.h"
#include "render/volume_texture.h"
#include "slice_params.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"

namespace vkvol::render {

class ViewAligned {
 public:
  static Result<ViewAligned> create(vk::Context& ctx);

  // Clears `target` to `clear_premultiplied` and composites the slice triangles (already in
  // back-to-front order) into it. Reads volume and table (SampledFragment). Enters: target in any
  // use; leaves: ColorAttachment.
  Result<void> record(vk::Context& ctx, VkCommandBuffer cmd, EyeTarget& target, VolumeTexture& volume,
                      TransferTexture& table, const gpu::SliceParams& params, std::span<const glm::vec3> triangles,
                      glm::vec4 clear_premultiplied);

 private:
  Result<VkPipeline> pipeline_for(vk::Context& ctx, VkFormat format);

  vk::Unique<VkSampler> sampler_;
  vk::Unique<VkDescriptorSetLayout> set_layout_;
  vk::Unique<VkPipelineLayout> layout_;
  vk::Unique<VkDescriptorPool> pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  std::map<VkFormat, vk::Unique<VkPipeline>> pipelines_;
  vk::Buffer params_;
  vk::Buffer vertices_;
};

}  // namespace vkvol::render
