#include "render/half_angle.h"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "render/early_termination.h"
#include "render/fragment_count.h"
#include "render/rendering_scope.h"
#include "slicing/half_angle.h"
#include "vk/check.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

VkFormat light_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return VK_FORMAT_R8_UNORM;
    case Precision::Float16: return VK_FORMAT_R16_SFLOAT;
    case Precision::Float32: return VK_FORMAT_R32_SFLOAT;
  }
  return VK_FORMAT_R16_SFLOAT;
}

gpu::HalfAngleParams half_angle_params(const Frame& frame, const Light& light, glm::dvec3 light_dir,
                                       const slicing::HalfAngleSlicing& plan, const glm::dmat4& light_view_proj) {
  gpu::HalfAngleParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.light_view_proj = glm::mat4(light_view_proj);
  params.eye_perspective =
      glm::vec4(glm::vec3(frame.camera.position), frame.camera.projection == Projection::Perspective ? 1.0f : 0.0f);
  params.view_axis = glm::vec4(glm::vec3(frame.camera.view_dir()), 0.0f);
  params.half_axis_spacing = glm::vec4(glm::vec3(plan.axis), float(plan.spacing_world));
  params.light_vector = light.type == LightType::Point ? glm::vec4(glm::vec3(light.position), 1.0f)
                                                       : glm::vec4(glm::vec3(light_dir), 0.0f);
  params.light_radiance_phase_g = glm::vec4(glm::vec3(light.color * light.intensity), float(frame.settings.phase_g));
  params.world_to_texel_scale = glm::vec4(glm::vec3(frame.volume.world_to_texel_scale()), 0.0f);
  params.world_to_texel_offset = glm::vec4(glm::vec3(frame.volume.world_to_texel_offset()), 0.0f);
  params.table_map = table_map(frame);
  return params;
}

Result<HalfAngle> HalfAngle::create(vk::Context& ctx) {
  HalfAngle t;
  VKVOL_ASSIGN(t.sampler_, vk::create_linear_clamp_sampler(ctx));
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
  };
  VKVOL_ASSIGN(t.descriptors_, vk::create_descriptor_sets(ctx, bindings));
  const VkDescriptorSetLayout set_layout = t.descriptors_.layout.get();
  VKVOL_ASSIGN(t.layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {}));
  VKVOL_ASSIGN(t.params_, vk::Buffer::create(ctx, sizeof(gpu::HalfAngleParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             vk::BufferKind::Dynamic, "half-angle parameters"));
  return t;
}

Result<void> HalfAngle::ensure_light_buffer(vk::Context& ctx, std::uint32_t width, std::uint32_t height,
                                            VkFormat format) {
  if (light_.get() && light_.extent().width == width && light_.extent().height == height && light_.format() == format)
    return {};
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_2D;
  desc.format = format;
  desc.extent = {width, height, 1};
  desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  desc.what = "light buffer";
  VKVOL_ASSIGN(light_, vk::Image::create(ctx, desc));
  return {};
}

Result<VkPipeline> HalfAngle::eye_pipeline(vk::Context& ctx, VkFormat format, vk::Blend blend, VkFormat mask_format) {
  const auto key = std::make_tuple(format, blend, mask_format);
  if (auto it = eye_pipelines_.find(key); it != eye_pipelines_.end()) return it->second.get();
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_half_eye_vert();
  desc.fragment_spirv = shaders::slice_half_eye_frag();
  desc.layout = layout_.get();
  desc.color_format = format;
  desc.blend = blend;
  desc.stencil_format = mask_format;
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, desc));
  const VkPipeline handle = pipeline.get();
  eye_pipelines_.emplace(key, std::move(pipeline));
  return handle;
}

Result<VkPipeline> HalfAngle::light_pipeline(vk::Context& ctx, VkFormat format) {
  if (auto it = light_pipelines_.find(format); it != light_pipelines_.end()) return it->second.get();
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_light_vert();
  desc.fragment_spirv = shaders::slice_half_light_frag();
  desc.layout = layout_.get();
  desc.color_format = format;
  desc.blend = vk::Blend::AccumulateOpacity;
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, desc));
  const VkPipeline handle = pipeline.get();
  light_pipelines_.emplace(format, std::move(pipeline));
  return handle;
}

Result<void> HalfAngle::record(Frame& frame) {
  if (frame.lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument, "the half-angle technique needs exactly one light (got " +
                                                      std::to_string(frame.lights.size()) + ")");
  vk::Context& ctx = frame.ctx;
  const VkCommandBuffer cmd = frame.cmd;
  const Light& light = frame.lights[0];
  const RenderSettings& settings = frame.settings;
  const Box box = frame.volume.bounds();

  const glm::dvec3 light_dir = slicing::light_travel_direction(light, box);
  const slicing::HalfAngleSlicing plan = slicing::plan_half_angle_slices(
      box, frame.camera.view_dir(), light_dir, settings.slices, settings.sample_distance_world);
  const auto light_w = std::uint32_t(settings.light_buffer_width > 0 ? settings.light_buffer_width : settings.width);
  const auto light_h = std::uint32_t(settings.light_buffer_height > 0 ? settings.light_buffer_height : settings.height);
  // Planes are placed in the whole box (spacing and positions do not depend on the data) and cut
  // to the visible data's region: what lies outside it has σ = 0 and changes neither buffer.
  const slicing::SliceTriangles slices = slicing::triangulate_planes(frame.draw_region(), plan.axis, plan.offsets);
  // The light pass draws the slices grown by a light texel: otherwise texels on the box's
  // silhouette (seen from the light) are never written, and eye samples on faces the light grazes
  // would read unattenuated light through bilinear filtering. The margin samples the clamped
  // border voxels, i.e. the medium continued for less than a texel.
  const double light_texel_world = 1.5 * box.diagonal() / double(std::min(light_w, light_h));
  // Without light passes (a dark light: render plan) the buffer stays cleared and no polygon is drawn into it.
  const slicing::SliceTriangles light_slices =
      frame.light_passes ? slicing::triangulate_planes(frame.draw_region().grown(light_texel_world), plan.axis, plan.offsets)
                         : slicing::SliceTriangles{};
  frame.slices_drawn = static_cast<int>(plan.offsets.size());
  frame.slice_spacing_world = plan.spacing_world;
  VKVOL_TRY(ensure_light_buffer(ctx, light_w, light_h, light_format(settings.precision)));
  const vk::Blend eye_blend = plan.eye_front_to_back ? vk::Blend::Under : vk::Blend::Over;
  assert((plan.eye_front_to_back || !frame.early_termination) && "the plan terminates front-to-back eye passes only");
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, frame.draw_box));
  VKVOL_ASSIGN(VkPipeline eye, eye_pipeline(ctx, frame.eye.image().format(), eye_blend, termination.mask_format()));
  VKVOL_ASSIGN(VkPipeline light_pass, light_pipeline(ctx, light_.format()));

  const glm::dmat4 light_view_proj = slicing::light_matrices(light, box).view_proj;
  const gpu::HalfAngleParams params = half_angle_params(frame, light, light_dir, plan, light_view_proj);

  // Host data for this render: the previous submission has completed, so overwriting is safe.
  std::memcpy(params_.mapped(), &params, sizeof(params));
  VKVOL_TRY(params_.flush(ctx));
  // Eye polygons first, the grown light polygons after them, in one buffer.
  const std::size_t eye_vertices = slices.vertices.size();
  std::vector<glm::vec3> vertices = slices.vertices;
  vertices.insert(vertices.end(), light_slices.vertices.begin(), light_slices.vertices.end());
  VKVOL_TRY(vk::Buffer::write_dynamic(ctx, vertices_, vertices.data(), vertices.size() * sizeof(glm::vec3),
                                      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "slice vertices"));
  const VkDescriptorSet set = descriptors_.sets[0];
  vk::DescriptorWriter()
      .sampled_image(0, sampler_.get(), frame.volume.image().view())
      .sampled_image(1, sampler_.get(), frame.table.image().view())
      .uniform_buffer(2, params_.get(), sizeof(gpu::HalfAngleParams))
      .sampled_image(3, sampler_.get(), light_.view())
      .update(ctx.device(), set);

  const VkBuffer vb = vertices_.get();
  const VkPipelineLayout layout = layout_.get();

  // Start: eye buffer cleared by its first pass, light buffer cleared to "no attenuation".
  vk::BarrierBatch start;
  start.transition_discarding(frame.eye.image(), vk::ImageUse::ColorAttachment);  // both are cleared
  start.transition_discarding(light_, vk::ImageUse::ColorAttachment);
  if (termination.active()) start.transition_discarding(frame.eye.termination_mask(), vk::ImageUse::StencilAttachment);
  start.transition(frame.volume.image(), vk::ImageUse::SampledFragment);
  start.transition(frame.table.image(), vk::ImageUse::SampledFragment);
  start.record(cmd);
  begin_scope(cmd, light_, VK_ATTACHMENT_LOAD_OP_CLEAR);
  end_scope(cmd);
  begin_scope(cmd, frame.eye.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);

  frame.fragments = projected_pixels(slices.vertices, frame.matrices.view_proj, settings.width, settings.height) +
                    projected_pixels(light_slices.vertices, light_view_proj, int(light_w), int(light_h));
  PassTimer* timer = frame.timer;
  const std::size_t n = plan.offsets.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Eye pass: slice i lit by the light that passed slices 0..i−1. A slice that misses the tight
    // box has nothing to draw: its scope and barriers are skipped.
    if (slices.count[i] > 0) {
      vk::BarrierBatch to_eye;
      to_eye.transition(light_, vk::ImageUse::SampledFragment);
      to_eye.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);  // orders blends across scopes
      termination.to_eye_pass(to_eye);
      to_eye.record(cmd);
      if (timer) timer->begin(cmd, PassKind::Eye);
      draw_in_scope(cmd, frame.eye.image(), {eye, layout, set, vb, slices.first[i], slices.count[i]}, termination.mask());
      if (timer) timer->end(cmd);
      termination.after_eye_pass(cmd, i + 1 < n);  // every few slices: stop the saturated pixels
    }

    if (i + 1 == n) break;  // nothing reads the light buffer after the last slice
    if (!frame.light_passes || light_slices.count[i] == 0) continue;
    // Light pass: slice i attenuates the light for the slices behind it.
    vk::BarrierBatch to_light;
    to_light.transition(light_, vk::ImageUse::ColorAttachment);
    to_light.record(cmd);
    if (timer) timer->begin(cmd, PassKind::Light);
    draw_in_scope(cmd, light_,
                  {light_pass, layout, set, vb, std::uint32_t(eye_vertices) + light_slices.first[i], light_slices.count[i]});
    ++frame.light_passes_drawn;
    if (timer) timer->end(cmd);
  }
  // Leave the eye buffer ordered after the last pass for the readback transition (a saturation
  // pass may have followed the last drawn eye pass).
  if (frame.eye.image().use() != vk::ImageUse::ColorAttachment) {
    vk::BarrierBatch end;
    end.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);
    end.record(cmd);
  }
  return {};
}

}  // namespace vkvol::render
