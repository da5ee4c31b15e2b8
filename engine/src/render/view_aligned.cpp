#include "render/view_aligned.h"

#include <cstring>

#include "render/early_termination.h"
#include "render/fragment_count.h"
#include "render/rendering_scope.h"
#include "slicing/half_angle.h"  // triangulate_planes
#include "slicing/view_slices.h"
#include "vk/check.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<ViewAligned> ViewAligned::create(vk::Context& ctx) {
  ViewAligned t;
  VKVOL_ASSIGN(t.sampler_, vk::create_linear_clamp_sampler(ctx));
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
  };
  VKVOL_ASSIGN(t.descriptors_, vk::create_descriptor_sets(ctx, bindings));
  const VkDescriptorSetLayout set_layout = t.descriptors_.layout.get();
  VKVOL_ASSIGN(t.layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {}));
  VKVOL_ASSIGN(t.params_, vk::Buffer::create(ctx, sizeof(gpu::SliceParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             vk::BufferKind::Dynamic, "slice parameters"));
  return t;
}

Result<VkPipeline> ViewAligned::pipeline_for(vk::Context& ctx, VkFormat format, VkFormat mask_format) {
  const auto key = std::make_pair(format, mask_format);
  auto it = pipelines_.find(key);
  if (it != pipelines_.end()) return it->second.get();
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_vert();
  desc.fragment_spirv = shaders::slice_view_frag();
  desc.layout = layout_.get();
  desc.color_format = format;
  desc.blend = mask_format == VK_FORMAT_UNDEFINED ? vk::Blend::Over : vk::Blend::Under;
  desc.stencil_format = mask_format;
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, desc));
  const VkPipeline handle = pipeline.get();
  pipelines_.emplace(key, std::move(pipeline));
  return handle;
}

Result<void> ViewAligned::record(Frame& frame) {
  vk::Context& ctx = frame.ctx;
  const VkCommandBuffer cmd = frame.cmd;
  EyeTarget& target = frame.eye;
  VolumeTexture& volume = frame.volume;
  TransferTexture& table = frame.table;
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, frame.draw_box));
  VKVOL_ASSIGN(VkPipeline pipeline, pipeline_for(ctx, target.image().format(), termination.mask_format()));

  const Box box = volume.bounds();
  const slicing::SlicePlan plan = slicing::plan_view_slices(box, frame.camera, frame.matrices.clip,
                                                            frame.settings.slices, frame.settings.sample_distance_world);
  // Planes placed in the whole box, polygons cut to the visible data's region (outside it σ = 0).
  // Terminating, the same polygons front to back, each slice's vertex range kept for the chunks.
  std::vector<glm::vec3> triangles;
  slicing::SliceTriangles front_to_back;
  if (termination.active()) {
    const double eye_offset = glm::dot(plan.axis, plan.eye);
    std::vector<double> offsets;
    for (auto d = plan.depths.rbegin(); d != plan.depths.rend(); ++d) offsets.push_back(eye_offset + *d);
    front_to_back = slicing::triangulate_planes(frame.draw_region(), plan.axis, offsets);
    triangles = std::move(front_to_back.vertices);
  } else {
    triangles = slicing::triangulate_slices(frame.draw_region(), plan);
  }
  frame.slices_drawn = static_cast<int>(plan.depths.size());
  frame.slice_spacing_world = plan.spacing_world;
  frame.fragments = projected_pixels(triangles, frame.matrices.view_proj, frame.settings.width, frame.settings.height);

  gpu::SliceParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.eye_perspective =
      glm::vec4(glm::vec3(frame.camera.position), frame.camera.projection == Projection::Perspective ? 1.0f : 0.0f);
  params.axis_spacing = glm::vec4(glm::vec3(plan.axis), float(plan.spacing_world));
  params.world_to_texel_scale = glm::vec4(glm::vec3(volume.world_to_texel_scale()), 0.0f);
  params.world_to_texel_offset = glm::vec4(glm::vec3(volume.world_to_texel_offset()), 0.0f);
  params.table_map = table_map(frame);

  // Host data for this render: the previous submission has completed, so overwriting is safe.
  std::memcpy(params_.mapped(), &params, sizeof(params));
  VKVOL_TRY(params_.flush(ctx));
  VKVOL_TRY(vk::Buffer::write_dynamic(ctx, vertices_, triangles.data(), triangles.size() * sizeof(glm::vec3),
                                      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "slice vertices"));
  const VkDescriptorSet set = descriptors_.sets[0];
  vk::DescriptorWriter()
      .sampled_image(0, sampler_.get(), volume.image().view())
      .sampled_image(1, sampler_.get(), table.image().view())
      .uniform_buffer(2, params_.get(), sizeof(gpu::SliceParams))
      .update(ctx.device(), set);

  vk::BarrierBatch before;
  before.transition_discarding(target.image(), vk::ImageUse::ColorAttachment);  // cleared on load
  if (termination.active()) before.transition_discarding(target.termination_mask(), vk::ImageUse::StencilAttachment);
  before.transition(volume.image(), vk::ImageUse::SampledFragment);
  before.transition(table.image(), vk::ImageUse::SampledFragment);
  before.record(cmd);

  const VkBuffer vb = vertices_.get();
  if (!termination.active()) {
    if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
    begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR);
    if (!triangles.empty()) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set, 0, nullptr);
      const VkDeviceSize offset = 0;
      vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
      // One draw for all slices: primitives blend in submission order, so back-to-front holds.
      vkCmdDraw(cmd, static_cast<std::uint32_t>(triangles.size()), 1, 0, 0);
    }
    end_scope(cmd);
    if (frame.timer) frame.timer->end(cmd);
    return {};
  }

  // Front to back: chunks of termination.interval() drawn slices, one draw each (primitives
  // blend in submission order), the saturation pass between them.
  begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);
  const std::vector<std::uint32_t>& first = front_to_back.first;
  const std::vector<std::uint32_t>& count = front_to_back.count;
  std::size_t i = 0;
  auto skip_empty = [&] {
    while (i < count.size() && count[i] == 0) ++i;
  };
  skip_empty();
  while (i < count.size()) {
    const std::uint32_t chunk_first = first[i];
    std::uint32_t chunk_end = chunk_first;
    for (int drawn = 0; i < count.size() && drawn < termination.interval(); skip_empty()) {
      chunk_end = first[i] + count[i];  // slices are consecutive in the vertex buffer
      ++drawn, ++i;
    }
    vk::BarrierBatch to_eye;
    to_eye.transition(target.image(), vk::ImageUse::ColorAttachment);  // after the saturation pass read it
    termination.to_eye_pass(to_eye);
    to_eye.record(cmd);
    if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
    draw_in_scope(cmd, target.image(), {pipeline, layout_.get(), set, vb, chunk_first, chunk_end - chunk_first},
                  termination.mask());
    if (frame.timer) frame.timer->end(cmd);
    if (i < count.size()) termination.mark_saturated(cmd);  // not after the last chunk
  }
  return {};
}

}  // namespace vkvol::render
