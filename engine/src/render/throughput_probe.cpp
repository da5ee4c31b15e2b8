#include "render/throughput_probe.h"

#include <cstring>

#include "render/fragment_count.h"
#include "render/rendering_scope.h"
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
  VKVOL_ASSIGN(t.descriptors_, vk::create_descriptor_sets(ctx, bindings));
  const VkDescriptorSetLayout set_layout = t.descriptors_.layout.get();
  VKVOL_ASSIGN(t.layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {}));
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
  VKVOL_TRY(params_.flush(ctx));
  VKVOL_TRY(vk::Buffer::write_dynamic(ctx, vertices_, triangles.data(), triangles.size() * sizeof(glm::vec3),
                                      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "probe vertices"));
  const VkDescriptorSet set = descriptors_.sets[0];
  vk::DescriptorWriter()
      .sampled_image(0, sampler_.get(), frame.volume.image().view())
      .uniform_buffer(2, params_.get(), sizeof(gpu::SliceParams))
      .update(ctx.device(), set);

  vk::BarrierBatch before;
  before.transition_discarding(frame.eye.image(), vk::ImageUse::ColorAttachment);  // cleared on load
  before.transition(frame.volume.image(), vk::ImageUse::SampledFragment);
  before.record(cmd);

  begin_scope(cmd, frame.eye.image(), VK_ATTACHMENT_LOAD_OP_CLEAR);
  if (!triangles.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set, 0, nullptr);
    const VkBuffer vb = vertices_.get();
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdDraw(cmd, static_cast<std::uint32_t>(triangles.size()), 1, 0, 0);
  }
  end_scope(cmd);
  return {};
}

}  // namespace vkvol::render
