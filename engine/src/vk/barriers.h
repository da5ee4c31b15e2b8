// The barrier vocabulary: every way vkvol uses an image is one ImageUse, and one table maps it
// to pipeline stage, access and layout. Recording code states only the use an image goes to.
#pragma once

#include <vulkan/vulkan.h>

#include <vector>

namespace vkvol::vk {

class Image;

enum class ImageUse {
  Undefined,         // contents may be discarded
  TransferDst,       // written by a copy or clear
  TransferSrc,       // read by a copy
  ColorAttachment,   // rendered to (and blended) in a rendering scope
  StencilAttachment, // stencil tested (and written) in a rendering scope
  SampledFragment,   // read through a sampler in fragment shaders
  SampledCompute,    // read through a sampler in compute shaders
  StorageCompute,    // written as a storage image in compute shaders
};

struct UseInfo {
  VkPipelineStageFlags2 stage;
  VkAccessFlags2 access;
  VkImageLayout layout;
};
UseInfo use_info(ImageUse use);

// Collects transitions and issues them as one vkCmdPipelineBarrier2. Transitions between two
// read-only uses in the same layout are skipped: reads need no ordering between themselves.
class BarrierBatch {
 public:
  void transition(Image& image, ImageUse to);
  // As transition(), but the contents may be discarded (old layout UNDEFINED): for images about
  // to be fully overwritten. The previous use still orders the barrier, so earlier reads finish.
  void transition_discarding(Image& image, ImageUse to);
  // Makes a transfer write to a host-visible buffer visible to vkMapMemory readers.
  void buffer_to_host(VkBuffer buffer);
  void record(VkCommandBuffer cmd);

 private:
  std::vector<VkImageMemoryBarrier2> images_;
  std::vector<VkBufferMemoryBarrier2> buffers_;
};

}  // namespace vkvol::vk
