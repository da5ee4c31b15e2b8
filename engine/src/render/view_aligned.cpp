#include "render/view_aligned.h"

#include "render/early_termination.h"
#include "render/rendering_scope.h"
#include "slice_params.h"
#include "vkvol_shaders.h"

namespace vkvol::render {
namespace {

std::span<const std::uint32_t> fragment_shader(ViewAligned::Shader shader) {
  switch (shader) {
    case ViewAligned::Shader::ProbeTrivial: return shaders::probe_trivial_frag();
    case ViewAligned::Shader::ProbeFetch: return shaders::probe_fetch_frag();
    case ViewAligned::Shader::Full: break;
  }
  return shaders::slice_view_frag();
}

// The plan's polygons (back to front, one range per slice) reordered front to back.
slicing::SliceTriangles front_to_back(const slicing::SliceTriangles& back_to_front) {
  slicing::SliceTriangles out;
  out.vertices.reserve(back_to_front.vertices.size());
  for (std::size_t i = back_to_front.count.size(); i-- > 0;) {
    out.first.push_back(std::uint32_t(out.vertices.size()));
    out.count.push_back(back_to_front.count[i]);
    const auto begin = back_to_front.vertices.begin() + std::ptrdiff_t(back_to_front.first[i]);
    out.vertices.insert(out.vertices.end(), begin, begin + std::ptrdiff_t(back_to_front.count[i]));
  }
  return out;
}

}  // namespace

Result<ViewAligned> ViewAligned::create(vk::Context& ctx) {
  ViewAligned t;
  // Binding 3: the pre-integrated table (read only when pre-integrating).
  VKVOL_ASSIGN(t.bindings_, TechniqueBindings::create(ctx, {.extra_textures = 1,
                                                            .params_bytes = sizeof(gpu::SliceParams),
                                                            .params_name = "slice parameters"}));
  return t;
}

Result<void> ViewAligned::record(Frame& frame, const plan::FramePlan& plan, Shader shader) {
  vk::Context& ctx = frame.ctx;
  VkCommandBuffer cmd = frame.cmd;
  EyeTarget& target = frame.eye;
  VolumeTexture& volume = frame.volume;
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, plan));
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_vert();
  desc.fragment_spirv = fragment_shader(shader);
  desc.layout = bindings_.layout.get();
  desc.color_format = target.image().format();
  desc.blend = termination.active() ? vk::Blend::Under : vk::Blend::Over;
  desc.stencil_format = termination.mask_format();
  const FragmentConstants constants(frame, plan);
  const VkSpecializationInfo specialization = constants.info();
  desc.fragment_specialization = &specialization;
  VKVOL_ASSIGN(VkPipeline pipeline, frame.pipelines.slice(ctx, desc));

  // Terminating, the same polygons front to back, each slice's vertex range kept for the chunks.
  const slicing::SliceTriangles reordered = termination.active() ? front_to_back(plan.eye) : slicing::SliceTriangles{};
  const slicing::SliceTriangles& slices = termination.active() ? reordered : plan.eye;

  const slicing::SlicePlan& sp = plan.view;
  gpu::SliceParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.eye_perspective =
      glm::vec4(glm::vec3(frame.camera.position), frame.camera.projection == Projection::Perspective ? 1.0f : 0.0f);
  params.axis_spacing = glm::vec4(glm::vec3(sp.axis), float(sp.spacing_world));
  params.world_to_texel_scale = glm::vec4(glm::vec3(volume.world_to_texel_scale()), 0.0f);
  params.world_to_texel_offset = glm::vec4(glm::vec3(volume.world_to_texel_offset()), 0.0f);
  params.table_map = table_map(frame);
  VKVOL_ASSIGN(params.clip, clip_params(plan));
  VKVOL_TRY(bindings_.write_params(ctx, params));
  VKVOL_TRY(bindings_.write_vertices(ctx, slices.vertices));
  const VkDescriptorSet set = bindings_.set();
  // The probe's shaders read no table, which may never have been uploaded: the volume fills the
  // binding then, so the set is complete.
  const VkImageView table_view = frame.table.valid() ? frame.table.image().view() : volume.image().view();
  vk::DescriptorWriter writer;
  writer.sampled_image(0, bindings_.sampler.get(), volume.image().view())
      .sampled_image(1, bindings_.sampler.get(), table_view)
      .uniform_buffer(2, bindings_.params_buffer.get(), sizeof(gpu::SliceParams));
  const bool preintegration_bound = frame.preintegrated && frame.preintegrated->valid();
  if (shader == Shader::Full && !preintegration_bound)
    return make_error(ErrorCode::Internal, "view-aligned: the pre-integrated table's binding is missing");
  if (preintegration_bound) writer.sampled_image(3, bindings_.sampler.get(), frame.preintegrated->image().view());
  writer.update(ctx.device(), set);

  vk::BarrierBatch before;
  before.transition_discarding(target.image(), vk::ImageUse::ColorAttachment);  // cleared on load
  if (termination.active()) before.transition_discarding(target.termination_mask(), vk::ImageUse::StencilAttachment);
  before.transition(volume.image(), vk::ImageUse::SampledFragment);
  if (frame.table.valid()) before.transition(frame.table.image(), vk::ImageUse::SampledFragment);
  if (preintegration_bound) before.transition(frame.preintegrated->image(), vk::ImageUse::SampledFragment);
  before.record(cmd);

  const VkBuffer vb = bindings_.vertices.get();
  const VkPipelineLayout layout = bindings_.layout.get();
  VkRect2D brick_rect;
  const VkRect2D* scissor = brick_scissor(plan, plan.brick_eye_rect, brick_rect);
  if (!termination.active() && (!frame.chunked || frame.chunks <= 1)) {
    if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
    begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR);
    // One draw for all slices: primitives blend in submission order, so back-to-front holds.
    if (!slices.vertices.empty())
      record_draw(cmd, {pipeline, layout, set, vb, 0, std::uint32_t(slices.vertices.size()), scissor});
    end_scope(cmd);
    if (frame.timer) frame.timer->end(cmd);
    return {};
  }
  if (!termination.active()) {
    // Chunked back to front: one draw per chunk of slices, each in a scope of its own that loads
    // what the previous chunk blended (the same primitives in the same order as one draw).
    const std::size_t n = slices.count.size();
    begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR);
    end_scope(cmd);
    for (std::size_t i = 0; i < n;) {
      const std::uint32_t chunk_first = slices.first[i];
      std::uint32_t chunk_end = chunk_first;
      do {
        chunk_end = slices.first[i] + slices.count[i];  // slices are consecutive in the vertex buffer
        ++i;
      } while (i < n && (i * frame.chunks / n == (i - 1) * frame.chunks / n));
      if (chunk_end > chunk_first) {
        vk::BarrierBatch order;
        order.transition(target.image(), vk::ImageUse::ColorAttachment);  // orders blends across scopes
        order.record(cmd);
        if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
        draw_in_scope(cmd, target.image(), {pipeline, layout, set, vb, chunk_first, chunk_end - chunk_first, scissor});
        if (frame.timer) frame.timer->end(cmd);
      }
      VKVOL_TRY(frame.slice_done(i, n));
      cmd = frame.cmd;
    }
    return {};
  }

  // Front to back: chunks of termination.interval() drawn slices, one draw each (primitives
  // blend in submission order), the saturation pass between them.
  begin_scope(cmd, target.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);
  const std::vector<std::uint32_t>& first = slices.first;
  const std::vector<std::uint32_t>& count = slices.count;
  std::size_t i = 0;
  auto skip_empty = [&] {
    while (i < count.size() && count[i] == 0) ++i;
  };
  skip_empty();
  while (i < count.size()) {
    if (i > 0) {
      VKVOL_TRY(frame.slice_done(i, count.size()));
      cmd = frame.cmd;
    }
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
    draw_in_scope(cmd, target.image(), {pipeline, layout, set, vb, chunk_first, chunk_end - chunk_first},
                  termination.mask());
    if (frame.timer) frame.timer->end(cmd);
    if (i < count.size()) termination.mark_saturated(cmd);  // not after the last chunk
  }
  return {};
}

}  // namespace vkvol::render
