#include "render/rendering_scope.h"

#include "vk/barriers.h"

namespace vkvol::render {

namespace {
VkRenderingAttachmentInfo stencil_attachment(const vk::Image& stencil, VkAttachmentLoadOp load) {
  VkRenderingAttachmentInfo info{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  info.imageView = stencil.view();
  info.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  info.loadOp = load;
  info.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  info.clearValue.depthStencil = {1.0f, 0};
  return info;
}

}  // namespace

void copy_rect_to_layer(VkCommandBuffer cmd, vk::Image& source, const slicing::PixelRect& rect, vk::Image& target,
                        std::uint32_t layer, VkOffset2D target_corner) {
  vk::BarrierBatch to_copy;
  to_copy.transition(source, vk::ImageUse::TransferSrc);
  to_copy.transition(target, vk::ImageUse::TransferDst);
  to_copy.record(cmd);
  VkImageCopy region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.srcOffset = {rect.x, rect.y, 0};
  region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, layer, 1};
  region.dstOffset = {target_corner.x, target_corner.y, 0};
  region.extent = {std::uint32_t(rect.width), std::uint32_t(rect.height), 1};
  vkCmdCopyImage(cmd, source.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target.get(),
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
}

void set_viewport_and_scissor(VkCommandBuffer cmd, VkExtent3D extent) {
  const VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {extent.width, extent.height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void begin_stencil_scope(VkCommandBuffer cmd, const vk::Image& stencil) {
  const VkExtent3D extent = stencil.extent();
  const VkRenderingAttachmentInfo attachment = stencil_attachment(stencil, VK_ATTACHMENT_LOAD_OP_LOAD);
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = {{0, 0}, {extent.width, extent.height}};
  rendering.layerCount = 1;
  rendering.pStencilAttachment = &attachment;
  vkCmdBeginRendering(cmd, &rendering);
  set_viewport_and_scissor(cmd, extent);
}

void begin_scope(VkCommandBuffer cmd, const vk::Image& image, VkAttachmentLoadOp load, VkClearColorValue clear,
                 const vk::Image* stencil) {
  const VkExtent3D extent = image.extent();
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = image.view();
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = load;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.clearValue.color = clear;
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = {{0, 0}, {extent.width, extent.height}};
  rendering.layerCount = 1;
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachments = &color;
  VkRenderingAttachmentInfo mask{};
  if (stencil) {
    mask = stencil_attachment(*stencil, load);
    rendering.pStencilAttachment = &mask;
  }
  vkCmdBeginRendering(cmd, &rendering);
  set_viewport_and_scissor(cmd, extent);
}

void record_draw(VkCommandBuffer cmd, const SliceDraw& draw) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw.pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw.layout, 0, 1, &draw.set, 0, nullptr);
  const VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &draw.vertices, &offset);
  if (draw.scissor) vkCmdSetScissor(cmd, 0, 1, draw.scissor);
  vkCmdDraw(cmd, draw.count, 1, draw.first, draw.first_instance);
}

void draw_in_scope(VkCommandBuffer cmd, const vk::Image& image, const SliceDraw& draw, const vk::Image* stencil) {
  begin_scope(cmd, image, VK_ATTACHMENT_LOAD_OP_LOAD, {{0.0f, 0.0f, 0.0f, 0.0f}}, stencil);
  record_draw(cmd, draw);
  end_scope(cmd);
}

}  // namespace vkvol::render
