#include "render/axis_aligned.h"

#include "axis_slice_params.h"
#include "render/rendering_scope.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<AxisAligned> AxisAligned::create(vk::Context& ctx) {
  AxisAligned t;
  VKVOL_ASSIGN(t.bindings_, TechniqueBindings::create(ctx, {.params_bytes = sizeof(gpu::AxisSliceParams),
                                                            .params_name = "axis slice parameters"}));
  return t;
}

Result<void> AxisAligned::record(Frame& frame, const plan::FramePlan& plan) {
  vk::Context& ctx = frame.ctx;
  const VkCommandBuffer cmd = frame.cmd;
  EyeTarget& target = frame.eye;
  VolumeTexture& volume = frame.volume;
  SliceStacks& stacks = *frame.stacks;
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_axis_vert();
  desc.fragment_spirv = shaders::slice_axis_frag();
  desc.layout = bindings_.layout.get();
  desc.color_format = target.image().format();
  desc.blend = vk::Blend::Over;
  const FragmentConstants constants(frame, plan);
  const VkSpecializationInfo specialization = constants.info();
  desc.fragment_specialization = &specialization;
  VKVOL_ASSIGN(VkPipeline pipeline, frame.pipelines.slice(ctx, desc));

  // Under perspective the stack follows the central view axis; per-fragment rays may lean
  // further, which the path length below accounts for.
  const Box box = volume.bounds();
  const slicing::AxisSlicePlan& ap = plan.axis;
  const std::vector<glm::vec3>& triangles = plan.eye.vertices;
  const int a = ap.axis, u = (a + 1) % 3, v = (a + 2) % 3;
  const glm::dvec3 scale = volume.world_to_texel_scale(), offset = volume.world_to_texel_offset();
  const double voxel_spacing = stacks.dims()[a] > 1 ? box.size()[a] / (stacks.dims()[a] - 1) : 1.0;
  glm::vec3 e_a(0.0f), e_u(0.0f), e_v(0.0f);
  e_a[a] = 1.0f;
  e_u[u] = float(scale[u]);
  e_v[v] = float(scale[v]);

  gpu::AxisSliceParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.eye_perspective =
      glm::vec4(glm::vec3(frame.camera.position), frame.camera.projection == Projection::Perspective ? 1.0f : 0.0f);
  params.view_dir = glm::vec4(glm::vec3(frame.camera.view_dir()), 0.0f);
  params.axis_half_slab = glm::vec4(e_a, float(0.5 * ap.spacing_world));
  params.layer_map = glm::vec4(float(1.0 / voxel_spacing), float(-box.min[a] / voxel_spacing), float(box.min[a]),
                               float(box.max[a]));
  params.u_map = glm::vec4(e_u, float(offset[u]));
  params.v_map = glm::vec4(e_v, float(offset[v]));
  params.table_map = table_map(frame);
  VKVOL_ASSIGN(params.clip, clip_params(plan));
  VKVOL_TRY(bindings_.write_params(ctx, params));
  VKVOL_TRY(bindings_.write_vertices(ctx, triangles, "axis slice vertices"));

  vk::Image& stack = stacks.stack(a);
  // A one-layer stack has a 2D (not array) view; it has no depth along its axis and no slices.
  const bool draw = !triangles.empty() && stack.layers() > 1;
  const VkDescriptorSet set = bindings_.set();
  if (draw) {
    vk::DescriptorWriter()
        .sampled_image(0, bindings_.sampler.get(), stack.view())
        .sampled_image(1, bindings_.sampler.get(), frame.table.image().view())
        .uniform_buffer(2, bindings_.params_buffer.get(), sizeof(gpu::AxisSliceParams))
        .update(ctx.device(), set);
  }

  vk::BarrierBatch before;
  before.transition_discarding(target.image(), vk::ImageUse::ColorAttachment);  // cleared on load
  before.transition(stack, vk::ImageUse::SampledFragment);
  before.transition(frame.table.image(), vk::ImageUse::SampledFragment);
  before.record(cmd);

  begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR);
  // One draw for all slices: primitives blend in submission order, so back-to-front holds.
  if (draw)
    record_draw(cmd, {pipeline, bindings_.layout.get(), set, bindings_.vertices.get(), 0, std::uint32_t(triangles.size())});
  end_scope(cmd);
  return {};
}

}  // namespace vkvol::render
