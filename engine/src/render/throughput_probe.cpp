#include "render/throughput_probe.h"

#include <cstring>

#include "render/fragment_count.h"
#include "vk/barriers.h"
#include "slice_params.h"
#include "slicing/view_slices.h"
#include "vk/check.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<ThroughputProbe> ThroughputProbe::create(vk::Context& ctx) {
  ThroughputProbe t;
  VKVOL_ASSIGN(t.sampler_, vk::create_linear_clamp_sampler(ctx));
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
  };
  VKVOL_ASSIGN(t.set_layout_, vk::create_descriptor_set_layout(ctx, bindings));
  const VkDescriptorSetLayout set_layout = t.set_layout_.get();
  VKVOL_ASSIGN(t.layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {}));
  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1},
                                        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}};
  VKVOL_ASSIGN(t.pool_, vk::create_descriptor_pool(ctx, sizes, 1));
  VKVOL_ASSIGN(t.set_, vk::allocate_descriptor_set(ctx, t.pool_.get(), set_layout));
  VKVOL_ASSIGN(t.params_, vk::Buffer::create(ctx, sizeof(gpu::SliceParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             vk::BufferKind::Dynamic, "probe parameters"));
  return t;
}

Result<VkPipeline> ThroughputProbe::pipeline_for(vk::Context& ctx, VkFormat format, ProbeShader shader) {
  const auto key = std::make_pair(format, shader);
  if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second.get();
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_vert();
  desc.fragment_spirv = shader == ProbeShader::Trivial ? shaders::probe_trivial_frag() : shaders::probe_fetch_frag();
  desc.layout = layout_.get();
  desc.color_format = format;
  desc.blend = vk::Blend::Over;
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, desc));
  const VkPipeline handle = pipeline.get();
  pipelines_.emplace(key, std::move(pipeline));
  return handle;
}

Result<void> ThroughputProbe::record(Frame& frame, ProbeShader shader) {
  vk::Context& ctx = frame.ctx;
  const VkCommandBuffer cmd = frame.cmd;
  VKVOL_ASSIGN(VkPipeline pipeline, pipeline_for(ctx, frame.eye.image().format(), shader));
  const Box box = frame.volume.bounds();
  const slicing::SlicePlan plan = slicing::plan_view_slices(box, frame.camera, frame.matrices.clip,
                                                            frame.settings.slices, frame.settings.sample_distance_world);
  const std::vector<glm::vec3> triangles = slicing::triangulate_slices(box, plan);
  frame.slices_drawn = static_cast<int>(plan.depths.size());
  frame.slice_spacing_world = plan.spacing_world;
  frame.fragments = projected_pixels(triangles, frame.matrices.view_proj, frame.settings.width, frame.settings.height);

  gpu::SliceParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.axis_spacing = glm::vec4(glm::vec3(plan.axis), float(plan.spacing_world));
  params.world_to_texel_scale = glm::vec4(glm::vec3(frame.volume.world_to_texel_scale()), 0.0f);
  params.world_to_texel_offset = glm::vec4(glm::vec3(frame.volume.world_to_texel_offset()), 0.0f);
  // Host data for this render: the previous submission has completed, so overwriting is safe.
  std::memcpy(params_.mapped(), &params, sizeof(params));
  const VkDeviceSize vertex_bytes = std::max<VkDeviceSize>(triangles.size() * sizeof(glm::vec3), sizeof(glm::vec3) * 3);
  if (!vertices_.get() || vertices_.size() < vertex_bytes) {
    VKVOL_ASSIGN(vertices_, vk::Buffer::create(ctx, vertex_bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                               vk::BufferKind::Dynamic, "probe vertices"));
  }
  if (!triangles.empty()) std::memcpy(vertices_.mapped(), triangles.data(), triangles.size() * sizeof(glm::vec3));
  VKVOL_TRY(params_.flush(ctx));
  VKVOL_TRY(vertices_.flush(ctx));

  const VkDescriptorImageInfo volume_info{sampler_.get(), frame.volume.image().view(),
                                          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  const VkDescriptorBufferInfo params_info{params_.get(), 0, sizeof(gpu::SliceParams)};
  VkWriteDescriptorSet writes[2] = {};
  for (auto& w : writes) {
    w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w.dstSet = set_;
    w.descriptorCount = 1;
  }
  writes[0].dstBinding = 0;
  writes[0].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  writes[0].pImageInfo = &volume_info;
  writes[1].dstBinding = 2;
  writes[1].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  writes[1].pBufferInfo = &params_info;
  vkUpdateDescriptorSets(ctx.device(), 2, writes, 0, nullptr);

  vk::BarrierBatch before;
  frame.eye.image().set_use(vk::ImageUse::Undefined);  // cleared on load
  before.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);
  before.transition(frame.volume.image(), vk::ImageUse::SampledFragment);
  before.record(cmd);

  const VkExtent3D extent = frame.eye.image().extent();
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = frame.eye.image().view();
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
  rendering.renderArea = {{0, 0}, {extent.width, extent.height}};
  rendering.layerCount = 1;
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachments = &color;
  vkCmdBeginRendering(cmd, &rendering);
  if (!triangles.empty()) {
    const VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {extent.width, extent.height}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_, 0, nullptr);
    const VkBuffer vb = vertices_.get();
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdDraw(cmd, static_cast<std::uint32_t>(triangles.size()), 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
  return {};
}

}  // namespace vkvol::render
