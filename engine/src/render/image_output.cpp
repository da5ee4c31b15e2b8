#include "render/image_output.h"

#include <string>

#include "render/rendering_scope.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/image.h"
#include "vk/pipeline.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<void> ImageOutput::check(vk::Context& ctx, int width, int height, const VulkanImageTarget& target) {
  auto bad = [](const std::string& what) { return make_error(ErrorCode::InvalidArgument, "VulkanImageTarget: " + what); };
  if (!target.image) return bad("image is null");
  if (target.width != width || target.height != height)
    return bad("image is " + std::to_string(target.width) + "x" + std::to_string(target.height) +
               " but the settings ask for " + std::to_string(width) + "x" + std::to_string(height));
  if (target.new_layout == VK_IMAGE_LAYOUT_UNDEFINED || target.new_layout == VK_IMAGE_LAYOUT_PREINITIALIZED)
    return bad("new_layout must be a layout an image can be left in (not UNDEFINED or PREINITIALIZED)");
  VkFormatProperties fp{};
  vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), target.format, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT))
    return make_error(ErrorCode::Unsupported, "VulkanImageTarget: the device cannot render to format " +
                                                  std::to_string(int(target.format)));
  return {};
}

Result<void> ImageOutput::write(vk::Context& ctx, vk::Commands& commands, PipelineCache& pipelines, EyeTarget& eye,
                                glm::dvec4 background, const VulkanImageTarget& target) {
  const VkExtent3D e = eye.extent();
  VKVOL_TRY(check(ctx, int(e.width), int(e.height), target));
  if (!layout_.get()) {
    VKVOL_ASSIGN(sampler_, vk::create_linear_clamp_sampler(ctx));
    const VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                               VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VKVOL_ASSIGN(set_, vk::create_descriptor_sets(ctx, {&binding, 1}));
    const VkDescriptorSetLayout set_layout = set_.layout.get();
    const VkPushConstantRange push{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(glm::vec4)};
    VKVOL_ASSIGN(layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {&push, 1}));
  }
  VKVOL_ASSIGN(const VkPipeline pipeline, pipelines.fullscreen(ctx, shaders::fullscreen_vert(),
                                                               shaders::composite_output_frag(), layout_.get(),
                                                               target.format));
  VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view_info.image = target.image;
  view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view_info.format = target.format;
  view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView raw_view = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateImageView(ctx.device(), &view_info, nullptr, &raw_view));
  const vk::Unique<VkImageView> view(ctx.device(), raw_view, vkDestroyImageView);
  vk::DescriptorWriter().sampled_image(0, sampler_.get(), eye.image().view()).update(ctx.device(), set_.sets[0]);

  VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
  vk::BarrierBatch to_sample;
  to_sample.transition(eye.image(), vk::ImageUse::SampledFragment);
  to_sample.record(cmd);
  // The application's image: from its layout (after the semaphore wait, which covers this stage)
  // to a colour attachment, every pixel overwritten.
  VkImageMemoryBarrier2 acquire{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  acquire.srcStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  acquire.srcAccessMask = VK_ACCESS_2_NONE;
  acquire.dstStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  acquire.dstAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  acquire.oldLayout = target.old_layout;
  acquire.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  acquire.srcQueueFamilyIndex = acquire.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  acquire.image = target.image;
  acquire.subresourceRange = view_info.subresourceRange;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &acquire;
  vkCmdPipelineBarrier2(cmd, &dep);

  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = view.get();
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = {{0, 0}, {e.width, e.height}};
  rendering.layerCount = 1;
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachments = &color;
  vkCmdBeginRendering(cmd, &rendering);
  set_viewport_and_scissor(cmd, e);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
  const VkDescriptorSet set = set_.sets[0];
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set, 0, nullptr);
  const glm::vec4 bg(glm::dvec3(background) * background.a, background.a);  // premultiplied
  vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof bg, &bg);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);

  // Into the layout the application asked for; its later use is ordered by the fence this call
  // waits on (same queue) or by `signal`.
  VkImageMemoryBarrier2 release = acquire;
  release.srcStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  release.srcAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  release.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  release.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
  release.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  release.newLayout = target.new_layout;
  dep.pImageMemoryBarriers = &release;
  vkCmdPipelineBarrier2(cmd, &dep);
  vk::BarrierBatch back;
  back.transition(eye.image(), vk::ImageUse::TransferSrc);
  back.record(cmd);
  return commands.submit_and_wait(target.wait, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, target.signal);
}

}  // namespace vkvol::render
