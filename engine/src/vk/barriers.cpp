#include "vk/barriers.h"

#include <cassert>

#include "vk/image.h"

namespace vkvol::vk {

UseInfo use_info(ImageUse use) {
  switch (use) {
    case ImageUse::Undefined:
      return {VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
    case ImageUse::TransferDst:
      return {VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
    case ImageUse::TransferSrc:
      return {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
    case ImageUse::ColorAttachment:
      // Blending reads the attachment as well as writing it.
      return {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
              VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
              VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    case ImageUse::StencilAttachment:
      // Tested before shading (early fragment tests), written by the stencil op.
      return {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
              VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
              VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    case ImageUse::SampledFragment:
      return {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    case ImageUse::SampledCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    case ImageUse::StorageCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_GENERAL};
  }
  return {VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
}

namespace {
bool is_read_only(ImageUse use) {
  return use == ImageUse::TransferSrc || use == ImageUse::SampledFragment || use == ImageUse::SampledCompute;
}
}  // namespace

void BarrierBatch::transition_discarding(Image& image, ImageUse to) {
  transition(image, to);
  if (!images_.empty() && images_.back().image == image.get()) {
    images_.back().oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    images_.back().srcAccessMask = VK_ACCESS_2_NONE;  // nothing written is kept
  }
}

void BarrierBatch::transition(Image& image, ImageUse to) {
  assert(to != ImageUse::Undefined && "Undefined is only a starting state");
  const ImageUse from = image.use();
  const UseInfo src = use_info(from), dst = use_info(to);
  if (from == to && is_read_only(from)) return;
  if (is_read_only(from) && is_read_only(to) && src.layout == dst.layout) {
    image.set_use(to);
    return;
  }
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = src.stage;
  // Only writes need making available; a read before a write needs an execution dependency only.
  b.srcAccessMask = src.access & (VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  b.dstStageMask = dst.stage;
  b.dstAccessMask = dst.access;
  b.oldLayout = src.layout;
  b.newLayout = dst.layout;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image.get();
  b.subresourceRange = {aspect_of(image.format()), 0, 1, 0, image.layers()};
  images_.push_back(b);
  image.set_use(to);
}

void BarrierBatch::buffer_to_host(VkBuffer buffer) {
  VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
  b.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
  b.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
  b.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
  b.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.buffer = buffer;
  b.offset = 0;
  b.size = VK_WHOLE_SIZE;
  buffers_.push_back(b);
}

void BarrierBatch::record(VkCommandBuffer cmd) {
  if (images_.empty() && buffers_.empty()) return;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = static_cast<std::uint32_t>(images_.size());
  dep.pImageMemoryBarriers = images_.data();
  dep.bufferMemoryBarrierCount = static_cast<std::uint32_t>(buffers_.size());
  dep.pBufferMemoryBarriers = buffers_.data();
  vkCmdPipelineBarrier2(cmd, &dep);
  images_.clear();
  buffers_.clear();
}

}  // namespace vkvol::vk
