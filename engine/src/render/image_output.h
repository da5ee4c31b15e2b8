// Writing a frame into an image the application owns (vkvol/vulkan_interop.h): one full-viewport
// pass that composites the eye buffer over the background into the image as a colour attachment,
// submitted with the application's semaphores.
#pragma once

#include "render/eye_target.h"
#include "render/pipeline_cache.h"
#include "vk/commands.h"
#include "vk/descriptors.h"
#include "vk/unique.h"
#include "vkvol/vulkan_interop.h"

namespace vkvol::render {

class ImageOutput {
 public:
  // Checks `target` against the frame's size and the device's formats, so a render can refuse it
  // before drawing anything.
  static Result<void> check(vk::Context& ctx, int width, int height, const VulkanImageTarget& target);
  // After a frame left the eye buffer in TransferSrc use: writes `target` and waits for it. The
  // eye buffer is left in TransferSrc again, where a replayed frame expects it.
  Result<void> write(vk::Context& ctx, vk::Commands& commands, PipelineCache& pipelines, EyeTarget& eye,
                     glm::dvec4 background, const VulkanImageTarget& target);

 private:
  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets set_;
  vk::Unique<VkPipelineLayout> layout_;
};

}  // namespace vkvol::render
