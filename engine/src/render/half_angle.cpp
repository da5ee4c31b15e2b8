#include "render/half_angle.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <glm/gtc/packing.hpp>

#include "render/early_termination.h"
#include "render/formats.h"
#include "render/rendering_scope.h"
#include "vk/upload.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

// Copies in and out serve a brick's incoming light and its transmittance map (vkvol/bricks.h).
constexpr VkImageUsageFlags kLightBufferUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                                VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;

Result<gpu::HalfAngleParams> half_angle_params(const Frame& frame, const plan::FramePlan& plan) {
  const Light& light = frame.lights[0];
  const plan::LightView& lv = plan.light_view;
  gpu::HalfAngleParams params{};
  params.view_proj = glm::mat4(frame.matrices.view_proj);
  params.light_view_proj = glm::mat4(lv.matrices.view_proj);
  params.eye_perspective =
      glm::vec4(glm::vec3(frame.camera.position), frame.camera.projection == Projection::Perspective ? 1.0f : 0.0f);
  params.view_axis = glm::vec4(glm::vec3(frame.camera.view_dir()), 0.0f);
  params.half_axis_spacing = glm::vec4(glm::vec3(plan.half_angle.axis), float(plan.half_angle.spacing_world));
  params.light_vector = light.type == LightType::Point ? glm::vec4(glm::vec3(light.position), 1.0f)
                                                       : glm::vec4(glm::vec3(lv.direction), 0.0f);
  params.light_radiance_phase_g = glm::vec4(glm::vec3(light.color * light.intensity), float(frame.settings.phase_g));
  params.world_to_texel_scale = glm::vec4(glm::vec3(frame.volume.world_to_texel_scale()), 0.0f);
  params.world_to_texel_offset = glm::vec4(glm::vec3(frame.volume.world_to_texel_offset()), 0.0f);
  params.table_map = table_map(frame);
  const SurfaceShading& surface = frame.tf->surface;
  params.surface = glm::vec4(float(surface.weight), float(surface.gradient_low), float(surface.gradient_high),
                             float(surface.shininess));
  params.surface_specular = glm::vec4(float(surface.specular), 0.0f, 0.0f, 0.0f);
  // A directional light's path through a slab is the same everywhere: the shaders' slab_path()
  // rule (half_angle_common.glsl) evaluated once.
  const double h_dot_l = std::abs(glm::dot(plan.half_angle.axis, lv.direction));
  params.light_path = glm::vec4(float(plan.half_angle.spacing_world / std::max(h_dot_l, 1e-4)), 0.0f, 0.0f, 0.0f);
  VKVOL_ASSIGN(params.clip, clip_params(plan));
  return params;
}

Result<HalfAngle> HalfAngle::create(vk::Context& ctx) {
  HalfAngle t;
  // Bindings 3, 4, 5 and 6: the light buffer, the gradient volume (read only with surface
  // shading), the pre-integrated table (read only when pre-integrating), a brick's light history
  // (read only by its eye frames).
  VKVOL_ASSIGN(t.bindings_, TechniqueBindings::create(ctx, {.extra_textures = 4,
                                                            .params_bytes = sizeof(gpu::HalfAngleParams),
                                                            .params_name = "half-angle parameters"}));
  return t;
}

Result<void> HalfAngle::record(Frame& frame, const plan::FramePlan& plan) {
  vk::Context& ctx = frame.ctx;
  VkCommandBuffer cmd = frame.cmd;
  const slicing::SliceTriangles& slices = plan.eye;        // cut to the visible data's region
  const slicing::SliceTriangles& light_slices = plan.light;  // grown by a light texel; none without light passes
  VKVOL_TRY(ensure_image(ctx, *plan.resource(plan::Resource::LightBuffer),
                         kLightBufferUsage, light_));
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, plan));

  const VkPipelineLayout layout = bindings_.layout.get();
  vk::SlicePipelineDesc eye_desc;
  eye_desc.vertex_spirv = shaders::slice_half_eye_vert();
  eye_desc.fragment_spirv = shaders::slice_half_eye_frag();
  eye_desc.layout = layout;
  eye_desc.color_format = frame.eye.image().format();
  eye_desc.blend = plan.half_angle.eye_front_to_back ? vk::Blend::Under : vk::Blend::Over;
  eye_desc.stencil_format = termination.mask_format();
  GradientVolume* gradient = plan.surface_shading ? frame.gradient : nullptr;
  if (plan.surface_shading && !gradient) return make_error(ErrorCode::Internal, "half-angle: the gradient volume is missing");
  if (!frame.preintegrated || !frame.preintegrated->valid())
    return make_error(ErrorCode::Internal, "half-angle: the pre-integrated table's binding is missing");
  const FragmentConstants constants(frame, plan, gradient != nullptr);  // surface shading, clip half-spaces, pre-integration
  const VkSpecializationInfo specialization = constants.info();
  eye_desc.fragment_specialization = &specialization;
  VKVOL_ASSIGN(VkPipeline eye, frame.pipelines.slice(ctx, eye_desc));
  vk::SlicePipelineDesc light_desc;
  light_desc.vertex_spirv = shaders::slice_light_vert();
  light_desc.fragment_spirv = shaders::slice_half_light_frag();
  light_desc.layout = layout;
  light_desc.color_format = light_.format();
  light_desc.blend = vk::Blend::AccumulateOpacity;
  light_desc.fragment_specialization = &specialization;
  VKVOL_ASSIGN(VkPipeline light_pass, frame.pipelines.slice(ctx, light_desc));

  // A brick's light history: recorded by a light-only frame, read by an eye frame (which then
  // draws no light passes); otherwise a stand-in fills its binding.
  const plan::ResourceNeed& light_need = *plan.resource(plan::Resource::LightBuffer);
  const slicing::PixelRect& window = plan.brick_light_rect;
  if (plan.record_history) {
    VKVOL_TRY(ensure_image(ctx, light_need, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           export_));
    if (window.width < 1 || window.height < 1)
      return make_error(ErrorCode::InvalidArgument, "the brick is not in the light's view: it has no light history");
    VKVOL_TRY(ensure_history(ctx, light_.format(), window.width, window.height, std::size_t(plan.brick_slice_count)));
    history_x0_ = window.x, history_y0_ = window.y, history_first_slice_ = plan.brick_first_slice;
  } else if (plan.light_from_history) {
    const VkExtent3D e = history_.extent();
    if (!history_.get() || history_x0_ != window.x || history_y0_ != window.y || int(e.width) != window.width ||
        int(e.height) != window.height || history_first_slice_ != plan.brick_first_slice ||
        history_.layers() < std::uint32_t(plan.brick_slice_count))
      return make_error(ErrorCode::InvalidArgument, "the light history is not this brick's (its window differs)");
  }
  if (!history_.get()) VKVOL_TRY(ensure_history(ctx, light_.format(), 1, 1, 2));
  vk::SlicePipelineDesc export_desc = light_desc;
  export_desc.fragment_spirv = shaders::slice_half_export_frag();
  export_desc.color_format = light_.format();
  VkPipeline export_pass = VK_NULL_HANDLE;
  if (plan.record_history) {
    VKVOL_ASSIGN(export_pass, frame.pipelines.slice(ctx, export_desc));
  }

  VKVOL_ASSIGN(gpu::HalfAngleParams params, half_angle_params(frame, plan));
  if (plan.light_from_history) {
    const VkExtent3D e = history_.extent();
    params.history_map = glm::vec4(float(light_need.width) / float(e.width), float(light_need.height) / float(e.height),
                                   -float(history_x0_) / float(e.width), -float(history_y0_) / float(e.height));
    params.history_slice = glm::vec4(float(history_first_slice_), 0.0f, 0.0f, 0.0f);
  }
  VKVOL_TRY(bindings_.write_params(ctx, params));
  // Eye polygons first, the grown light polygons after them, in one buffer.
  const std::size_t eye_vertices = slices.vertices.size();
  std::vector<glm::vec3> vertices = slices.vertices;
  vertices.insert(vertices.end(), light_slices.vertices.begin(), light_slices.vertices.end());
  VKVOL_TRY(bindings_.write_vertices(ctx, vertices));
  const VkDescriptorSet set = bindings_.set();
  const VkSampler sampler = bindings_.sampler.get();
  vk::DescriptorWriter()
      .sampled_image(0, sampler, frame.volume.image().view())
      .sampled_image(1, sampler, frame.table.image().view())
      .uniform_buffer(2, bindings_.params_buffer.get(), sizeof(gpu::HalfAngleParams))
      .sampled_image(3, sampler, light_.view())
      // Without surfaces the gradient binding is unused; the volume fills it so the set is complete.
      .sampled_image(4, sampler, gradient ? gradient->image().view() : frame.volume.image().view())
      .sampled_image(5, sampler, frame.preintegrated->image().view())
      .sampled_image(6, sampler, history_.view())
      .update(ctx.device(), set);
  const VkBuffer vb = bindings_.vertices.get();

  // Start: eye buffer cleared by its first pass, light buffer cleared to "no attenuation".
  // A brick's light buffer may start from the light that reached it (preload_light).
  const bool preloaded = std::exchange(preloaded_, false);
  vk::BarrierBatch start;
  start.transition_discarding(frame.eye.image(), vk::ImageUse::ColorAttachment);  // both are cleared
  if (preloaded) start.transition(light_, vk::ImageUse::ColorAttachment);
  else start.transition_discarding(light_, vk::ImageUse::ColorAttachment);
  if (termination.active()) start.transition_discarding(frame.eye.termination_mask(), vk::ImageUse::StencilAttachment);
  start.transition(frame.volume.image(), vk::ImageUse::SampledFragment);
  start.transition(frame.table.image(), vk::ImageUse::SampledFragment);
  if (gradient) start.transition(gradient->image(), vk::ImageUse::SampledFragment);
  start.transition(frame.preintegrated->image(), vk::ImageUse::SampledFragment);
  if (plan.record_history) start.transition_discarding(history_, vk::ImageUse::TransferDst);
  else start.transition(history_, vk::ImageUse::SampledFragment);
  start.record(cmd);
  if (plan.record_history) {
    // Texels no slice of this brick takes stay 0, so bricks' histories add up.
    const VkClearColorValue zero{{0.0f, 0.0f, 0.0f, 0.0f}};
    const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, history_.layers()};
    vkCmdClearColorImage(cmd, history_.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &all);
  }
  if (!preloaded) {
    begin_scope(cmd, light_, VK_ATTACHMENT_LOAD_OP_CLEAR);
    end_scope(cmd);
  }
  begin_scope(cmd, frame.eye.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);

  PassTimer* timer = frame.timer;
  VkRect2D eye_rect, light_rect;
  const VkRect2D* eye_scissor = brick_scissor(plan, plan.brick_eye_rect, eye_rect);
  const VkRect2D* light_scissor = brick_scissor(plan, plan.brick_light_rect, light_rect);
  const std::size_t n = plan.half_angle.offsets.size();
  for (std::size_t i = 0; i < n; ++i) {
    VKVOL_TRY(frame.slice_done(i, n));
    cmd = frame.cmd;
    // Eye pass: slice i lit by the light that passed slices 0..i−1. A slice that misses the tight
    // box has nothing to draw: its scope and barriers are skipped.
    if (slices.count[i] > 0 && !plan.light_only) {
      vk::BarrierBatch to_eye;
      to_eye.transition(light_, vk::ImageUse::SampledFragment);
      to_eye.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);  // orders blends across scopes
      termination.to_eye_pass(to_eye);
      to_eye.record(cmd);
      if (timer) timer->begin(cmd, PassKind::Eye);
      draw_in_scope(cmd, frame.eye.image(),
                    {eye, layout, set, vb, slices.first[i], slices.count[i], eye_scissor, std::uint32_t(i)},
                    termination.mask());
      if (timer) timer->end(cmd);
      termination.after_eye_pass(cmd, i + 1 < n);  // every few slices: stop the saturated pixels
    }

    const int layer = int(i) - plan.brick_first_slice;
    if (plan.record_history && light_slices.count[i] > 0 && layer >= 0 && layer < plan.brick_slice_count) {
      // The light before slice i at the texels this brick's slice-i samples fall on: drawn with
      // the light pass's own polygons, so it keeps exactly the texels that pass will.
      vk::BarrierBatch to_export;
      to_export.transition(light_, vk::ImageUse::SampledFragment);
      to_export.transition_discarding(export_, vk::ImageUse::ColorAttachment);
      to_export.record(cmd);
      begin_scope(cmd, export_, VK_ATTACHMENT_LOAD_OP_CLEAR);
      record_draw(cmd, {export_pass, layout, set, vb, std::uint32_t(eye_vertices) + light_slices.first[i],
                        light_slices.count[i], light_scissor});
      end_scope(cmd);
      copy_rect_to_layer(cmd, export_, window, history_, std::uint32_t(layer), {0, 0});
    }
    // Nothing reads the light buffer after the last slice, except a brick's transmittance map;
    // an eye frame lit from the history draws no light passes.
    if (i + 1 == n && !plan.light_only) break;
    if (!plan.light_passes || light_slices.count[i] == 0 || plan.light_from_history) continue;
    // Light pass: slice i attenuates the light for the slices behind it.
    vk::BarrierBatch to_light;
    to_light.transition(light_, vk::ImageUse::ColorAttachment);
    to_light.record(cmd);
    if (timer) timer->begin(cmd, PassKind::Light);
    draw_in_scope(cmd, light_,
                  {light_pass, layout, set, vb, std::uint32_t(eye_vertices) + light_slices.first[i], light_slices.count[i],
                   light_scissor});
    ++frame.light_passes_drawn;
    if (timer) timer->end(cmd);
  }
  if (plan.record_history) {
    vk::BarrierBatch done;
    done.transition(history_, vk::ImageUse::SampledFragment);
    done.record(cmd);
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

namespace {

// Light-buffer texels of `format` from values in [0, 1].
Result<std::vector<std::byte>> to_light_texels(VkFormat format, std::span<const float> values) {
  std::vector<std::byte> texels;
  const auto put = [&](auto v) {
    const auto* b = reinterpret_cast<const std::byte*>(&v);
    texels.insert(texels.end(), b, b + sizeof(v));
  };
  for (float v : values) {
    switch (format) {
      case VK_FORMAT_R32_SFLOAT: put(v); break;
      case VK_FORMAT_R16_SFLOAT: put(std::uint16_t(glm::packHalf1x16(v))); break;
      case VK_FORMAT_R8_UNORM: put(std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f))); break;
      default: return make_error(ErrorCode::Internal, "half-angle: no conversion to the light buffer's format");
    }
  }
  return texels;
}

}  // namespace

Result<void> HalfAngle::preload_light(vk::Context& ctx, vk::Commands& commands, const plan::ResourceNeed& need,
                                      std::span<const float> transmittance) {
  if (transmittance.size() != std::size_t(need.width) * std::size_t(need.height))
    return make_error(ErrorCode::InvalidArgument,
                      "the incoming light has " + std::to_string(transmittance.size()) + " texels, the light buffer " +
                          std::to_string(need.width) + "x" + std::to_string(need.height));
  VKVOL_TRY(ensure_image(ctx, need, kLightBufferUsage, light_));
  std::vector<float> attenuation(transmittance.size());  // the buffer holds 1 − T
  for (std::size_t i = 0; i < attenuation.size(); ++i) attenuation[i] = 1.0f - transmittance[i];
  VKVOL_ASSIGN(const std::vector<std::byte> texels, to_light_texels(light_.format(), attenuation));
  VKVOL_TRY(vk::upload_image(ctx, commands, light_, texels, vk::ImageUse::ColorAttachment));
  preloaded_ = true;
  return {};
}

Result<void> HalfAngle::ensure_history(vk::Context& ctx, VkFormat format, int width, int height, std::size_t slices) {
  // Two layers at least: a one-layer image would get a 2D view, the shader reads an array.
  const auto layers = std::uint32_t(std::max<std::size_t>(slices, 2));
  const VkExtent3D e = history_.extent();
  if (history_.get() && history_.format() == format && int(e.width) == width && int(e.height) == height &&
      history_.layers() == layers)
    return {};
  vk::ImageDesc desc;
  desc.format = format;
  desc.extent = {std::uint32_t(width), std::uint32_t(height), 1};
  desc.layers = layers;
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  desc.what = "light history";
  history_ = vk::Image();  // free the old one first
  VKVOL_ASSIGN(history_, vk::Image::create(ctx, desc));
  return {};
}

Result<LightHistory> HalfAngle::read_history(vk::Context& ctx, vk::Commands& commands) {
  if (!history_.get() || history_.format() != VK_FORMAT_R32_SFLOAT)
    return make_error(ErrorCode::InvalidArgument, "a light history is kept at 32f light precision");
  const VkExtent3D e = history_.extent();
  const VkDeviceSize layer_bytes = VkDeviceSize(e.width) * e.height * sizeof(float);
  VKVOL_ASSIGN(vk::Buffer readback, vk::download_image(ctx, commands, history_, vk::ImageUse::SampledFragment));
  LightHistory h;
  h.x0 = history_x0_, h.y0 = history_y0_, h.first_slice = history_first_slice_;
  h.width = int(e.width), h.height = int(e.height), h.layers = int(history_.layers());
  const auto* src = static_cast<const float*>(readback.mapped());
  h.attenuation.assign(src, src + std::size_t(layer_bytes / sizeof(float)) * history_.layers());
  return h;
}

Result<void> HalfAngle::set_history(vk::Context& ctx, vk::Commands& commands, const LightHistory& history) {
  const std::size_t texels = std::size_t(history.width) * std::size_t(history.height) * std::size_t(history.layers);
  if (history.width < 1 || history.height < 1 || history.layers < 2 || history.attenuation.size() != texels)
    return make_error(ErrorCode::InvalidArgument, "a light history needs width x height x layers (>= 2) values");
  VKVOL_TRY(ensure_history(ctx, VK_FORMAT_R32_SFLOAT, history.width, history.height, std::size_t(history.layers)));
  history_x0_ = history.x0, history_y0_ = history.y0, history_first_slice_ = history.first_slice;
  const auto* bytes = reinterpret_cast<const std::byte*>(history.attenuation.data());
  return vk::upload_image(ctx, commands, history_, {bytes, texels * sizeof(float)}, vk::ImageUse::SampledFragment);
}

Result<std::vector<float>> HalfAngle::read_transmittance(vk::Context& ctx, vk::Commands& commands) {
  if (!light_.get()) return make_error(ErrorCode::InvalidArgument, "no half-angle render has run yet");
  const VkExtent3D e = light_.extent();
  VKVOL_ASSIGN(vk::Buffer readback, vk::download_image(ctx, commands, light_, vk::ImageUse::SampledFragment));
  const std::size_t n = std::size_t(e.width) * e.height;
  std::vector<float> t(n);
  const void* texels = readback.mapped();
  for (std::size_t i = 0; i < n; ++i) {
    float attenuation = 0.0f;
    switch (light_.format()) {
      case VK_FORMAT_R16_SFLOAT: attenuation = glm::unpackHalf1x16(static_cast<const std::uint16_t*>(texels)[i]); break;
      case VK_FORMAT_R8_UNORM: attenuation = float(static_cast<const std::uint8_t*>(texels)[i]) / 255.0f; break;
      default: attenuation = static_cast<const float*>(texels)[i]; break;
    }
    t[i] = 1.0f - attenuation;
  }
  return t;
}

}  // namespace vkvol::render
