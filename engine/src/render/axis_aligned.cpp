#include "render/axis_aligned.h"

#include <algorithm>
#include <cstring>

#include "axis_slice_params.h"
#include "render/rendering_scope.h"
#include "slicing/axis_slices.h"
#include "vk/check.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<AxisAligned> AxisAligned::create(vk::Context& ctx) {
  AxisAligned t;
  VKVOL_ASSIGN(t.build_commands_, vk::Commands::create(ctx));
  VKVOL_ASSIGN(t.sampler_, vk::create_linear_clamp_sampler(ctx));
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
  };
  VKVOL_ASSIGN(t.descriptors_, vk::create_descriptor_sets(ctx, bindings));
  const VkDescriptorSetLayout set_layout = t.descriptors_.layout.get();
  VKVOL_ASSIGN(t.layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {}));
  VKVOL_ASSIGN(t.params_, vk::Buffer::create(ctx, sizeof(gpu::AxisSliceParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             vk::BufferKind::Dynamic, "axis slice parameters"));
  return t;
}

Result<VkPipeline> AxisAligned::pipeline_for(vk::Context& ctx, VkFormat format) {
  auto it = pipelines_.find(format);
  if (it != pipelines_.end()) return it->second.get();
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_axis_vert();
  desc.fragment_spirv = shaders::slice_axis_frag();
  desc.layout = layout_.get();
  desc.color_format = format;
  desc.blend = vk::Blend::Over;
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, desc));
  const VkPipeline handle = pipeline.get();
  pipelines_.emplace(format, std::move(pipeline));
  return handle;
}

Result<void> AxisAligned::record(Frame& frame) {
  vk::Context& ctx = frame.ctx;
  const VkCommandBuffer cmd = frame.cmd;
  EyeTarget& target = frame.eye;
  VolumeTexture& volume = frame.volume;
  TransferTexture& table = frame.table;
  VKVOL_ASSIGN(VkPipeline pipeline, pipeline_for(ctx, target.image().format()));
  if (!stacks_) {
    VKVOL_ASSIGN(auto built, SliceStacks::build(ctx, build_commands_, volume));
    stacks_.emplace(std::move(built));
  }

  // Under perspective the stack follows the central view axis; per-fragment rays may lean
  // further, which the path length below accounts for.
  const Box box = volume.bounds();
  const glm::dvec3 view_dir = frame.camera.view_dir();
  const slicing::AxisSlicePlan plan = slicing::plan_axis_slices(
      box, stacks_->dims(), view_dir, frame.settings.slices, frame.settings.sample_distance_world);
  const std::vector<glm::vec3> triangles = slicing::triangulate_axis_slices(box, plan);
  frame.slices_drawn = static_cast<int>(plan.slices.size());
  frame.slice_spacing_world = plan.spacing_world;

  const int a = plan.axis, u = (a + 1) % 3, v = (a + 2) % 3;
  const glm::dvec3 scale = volume.world_to_texel_scale(), offset = volume.world_to_texel_offset();
  const double voxel_spacing = stacks_->dims()[a] > 1 ? box.size()[a] / (stacks_->dims()[a] - 1) : 1.0;
  glm::vec3 e_a(0.0f), e_u(0.0f), e_v(0.0f);
  e_a[a] = 1.0f;
  e_u[u] = float(scale[u]);
  e_v[v] = float(scale[v]);

  gpu::AxisSliceParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.eye_perspective =
      glm::vec4(glm::vec3(frame.camera.position), frame.camera.projection == Projection::Perspective ? 1.0f : 0.0f);
  params.view_dir = glm::vec4(glm::vec3(view_dir), 0.0f);
  params.axis_half_slab = glm::vec4(e_a, float(0.5 * plan.spacing_world));
  params.layer_map = glm::vec4(float(1.0 / voxel_spacing), float(-box.min[a] / voxel_spacing), float(box.min[a]),
                               float(box.max[a]));
  params.u_map = glm::vec4(e_u, float(offset[u]));
  params.v_map = glm::vec4(e_v, float(offset[v]));
  params.table_map = table_map(frame);

  // Host data for this render: the previous submission has completed, so overwriting is safe.
  std::memcpy(params_.mapped(), &params, sizeof(params));
  VKVOL_TRY(params_.flush(ctx));
  VKVOL_TRY(vk::Buffer::write_dynamic(ctx, vertices_, triangles.data(), triangles.size() * sizeof(glm::vec3),
                                      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "axis slice vertices"));

  vk::Image& stack = stacks_->stack(a);
  // A one-layer stack has a 2D (not array) view; it has no depth along its axis and no slices.
  const bool draw = !triangles.empty() && stack.layers() > 1;
  const VkDescriptorSet set = descriptors_.sets[0];
  if (draw) {
    vk::DescriptorWriter()
        .sampled_image(0, sampler_.get(), stack.view())
        .sampled_image(1, sampler_.get(), table.image().view())
        .uniform_buffer(2, params_.get(), sizeof(gpu::AxisSliceParams))
        .update(ctx.device(), set);
  }

  vk::BarrierBatch before;
  before.transition_discarding(target.image(), vk::ImageUse::ColorAttachment);  // cleared on load
  before.transition(stack, vk::ImageUse::SampledFragment);
  before.transition(table.image(), vk::ImageUse::SampledFragment);
  before.record(cmd);

  begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR);
  if (draw) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set, 0, nullptr);
    const VkBuffer vb = vertices_.get();
    const VkDeviceSize vb_offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &vb_offset);
    // One draw for all slices: primitives blend in submission order, so back-to-front holds.
    vkCmdDraw(cmd, static_cast<std::uint32_t>(triangles.size()), 1, 0, 0);
  }
  end_scope(cmd);
  return {};
}

}  // namespace vkvol::render
