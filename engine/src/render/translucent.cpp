#include "render/translucent.h"

#include "scene/diffusion.h"

#include "render/early_termination.h"
#include "render/formats.h"
#include "render/half_angle.h"
#include "render/rendering_scope.h"
#include "translucent_params.h"
#include "vk/upload.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<Translucent> Translucent::create(vk::Context& ctx) {
  Translucent t;
  // Bindings 3-5: the light buffer read, the indirect extinction table, the gradient volume; one
  // set per light buffer.
  VKVOL_ASSIGN(t.bindings_, TechniqueBindings::create(ctx, {.extra_textures = 3,
                                                            .params_bytes = sizeof(gpu::TranslucentParams),
                                                            .params_name = "translucency parameters",
                                                            .sets = 2,
                                                            .push_constant_bytes = sizeof(gpu::LightSlicePush)}));
  return t;
}

Result<void> Translucent::record(Frame& frame, const plan::FramePlan& plan) {
  vk::Context& ctx = frame.ctx;
  VkCommandBuffer cmd = frame.cmd;
  const Box& draw_box = plan.draw_box;  // polygons are clipped to the visible data (tight proxy geometry)
  const slicing::HalfAngleSlicing& hp = plan.half_angle;
  const slicing::SliceTriangles& slices = plan.eye;
  const plan::LightView& lv = plan.light_view;
  TransferTexture& indirect_table = *frame.indirect_table;
  GradientVolume* gradient = plan.surface_shading ? frame.gradient : nullptr;

  // Read back for diagnostics: also a transfer source.
  for (vk::Image& image : light_)
    VKVOL_TRY(ensure_image(ctx, *plan.resource(plan::Resource::TranslucencyLightBuffers),
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           image));
  const bool surface = gradient != nullptr;
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, plan));
  const VkPipelineLayout layout = bindings_.layout.get();
  const FragmentConstants constants(frame, plan, surface);  // surface shading, clip half-spaces
  const VkSpecializationInfo specialization = constants.info();
  vk::SlicePipelineDesc eye_desc;
  eye_desc.vertex_spirv = shaders::slice_half_eye_vert();
  eye_desc.fragment_spirv = shaders::translucent_eye_frag();
  eye_desc.layout = layout;
  eye_desc.color_format = frame.eye.image().format();
  eye_desc.blend = hp.eye_front_to_back ? vk::Blend::Under : vk::Blend::Over;
  eye_desc.fragment_specialization = &specialization;
  eye_desc.stencil_format = termination.mask_format();
  VKVOL_ASSIGN(VkPipeline eye, frame.pipelines.slice(ctx, eye_desc));
  VKVOL_ASSIGN(VkPipeline light_pass, frame.pipelines.fullscreen(ctx, shaders::translucent_light_vert(),
                                                                  shaders::translucent_light_frag(), layout,
                                                                  light_[0].format(), &specialization));

  gpu::TranslucentParams params{};
  VKVOL_ASSIGN(params.base, half_angle_params(frame, plan));
  params.inv_light_view_proj = glm::mat4(lv.matrices.inv_view_proj);
  // Grown by a light texel so silhouette texels are attenuated (see half_angle.cpp).
  params.grown_box_min = glm::vec4(glm::vec3(draw_box.min - glm::dvec3(lv.grow_world)), 0.0f);
  params.grown_box_max = glm::vec4(glm::vec3(draw_box.max + glm::dvec3(lv.grow_world)), 0.0f);
  // z: the physical indirect model (shaders/include/diffusion.glsl), uniform over the frame; w: its
  // escape rate outside the medium.
  const bool physical = frame.tf && frame.tf->indirect.model == IndirectModel::Physical;
  params.blur_taps = glm::vec4(float(lv.blur_tap_weight), float(physical ? lv.blur_tap_distance : lv.blur_tap_offset),
                               physical ? 1.0f : 0.0f,
                               physical ? float(diffusion::escape_rate(frame.table_data)) : 0.0f);
  VKVOL_TRY(bindings_.write_params(ctx, params));
  VKVOL_TRY(bindings_.write_vertices(ctx, slices.vertices));

  // Two sets that differ only in which light buffer is `cur`: no descriptor updates per slice.
  // Without surfaces the gradient binding is unused; the volume fills it so the set is complete.
  const VkImageView gradient_view = gradient ? gradient->image().view() : frame.volume.image().view();
  const VkSampler sampler = bindings_.sampler.get();
  for (int k = 0; k < 2; ++k)
    vk::DescriptorWriter()
        .sampled_image(0, sampler, frame.volume.image().view())
        .sampled_image(1, sampler, frame.table.image().view())
        .uniform_buffer(2, bindings_.params_buffer.get(), sizeof(gpu::TranslucentParams))
        .sampled_image(3, sampler, light_[k].view())
        .sampled_image(4, sampler, indirect_table.image().view())
        .sampled_image(5, sampler, gradient_view)
        .update(ctx.device(), bindings_.set(std::size_t(k)));
  const VkBuffer vb = bindings_.vertices.get();

  // Start: the eye buffer clears in its first pass; light buffer 0 starts fully lit (T = 1).
  vk::BarrierBatch start;
  start.transition_discarding(frame.eye.image(), vk::ImageUse::ColorAttachment);
  start.transition_discarding(light_[0], vk::ImageUse::ColorAttachment);
  start.transition_discarding(light_[1], vk::ImageUse::ColorAttachment);
  if (termination.active()) start.transition_discarding(frame.eye.termination_mask(), vk::ImageUse::StencilAttachment);
  start.transition(frame.volume.image(), vk::ImageUse::SampledFragment);
  start.transition(frame.table.image(), vk::ImageUse::SampledFragment);
  start.transition(indirect_table.image(), vk::ImageUse::SampledFragment);
  if (gradient) start.transition(gradient->image(), vk::ImageUse::SampledFragment);
  start.record(cmd);
  // Both start fully lit (no attenuation, A = 0). Light pass i draws only the texels passes 0..i
  // can have changed (the plan's pass rectangles); outside them the buffer it writes holds the
  // right value already, since the two buffers differ only where the last pass changed texels.
  for (const vk::Image& buffer : light_) {
    begin_scope(cmd, buffer, VK_ATTACHMENT_LOAD_OP_CLEAR);
    end_scope(cmd);
  }
  begin_scope(cmd, frame.eye.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);

  int cur = 0;
  const std::size_t n = hp.offsets.size();
  for (std::size_t i = 0; i < n; ++i) {
    VKVOL_TRY(frame.slice_done(i, n));
    cmd = frame.cmd;
    // Eye pass: slice i lit by the light in `cur` (what passed slices 0..i−1).
    vk::BarrierBatch to_eye;
    to_eye.transition(light_[cur], vk::ImageUse::SampledFragment);
    to_eye.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);  // orders blends across scopes
    termination.to_eye_pass(to_eye);
    to_eye.record(cmd);
    if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
    draw_in_scope(cmd, frame.eye.image(), {eye, layout, bindings_.set(std::size_t(cur)), vb, slices.first[i], slices.count[i]},
                  termination.mask());
    if (frame.timer) frame.timer->end(cmd);
    termination.after_eye_pass(cmd, i + 1 < n);  // every few slices: stop the saturated pixels
    // Nothing reads the light after the last slice, nor a dark light's (its radiance is zero).
    if (i + 1 == n || !plan.light_passes) continue;

    // Light pass: cur → next through slice i; then the two swap roles.
    const int next = 1 - cur;
    vk::BarrierBatch to_light;
    to_light.transition(light_[next], vk::ImageUse::ColorAttachment);  // kept outside the pass rectangle
    to_light.record(cmd);
    if (frame.timer) frame.timer->begin(cmd, PassKind::Light);
    begin_scope(cmd, light_[next], VK_ATTACHMENT_LOAD_OP_LOAD);
    const slicing::PixelRect& rect = lv.pass_rects[i];
    const VkRect2D scissor{{rect.x, rect.y}, {std::uint32_t(rect.width), std::uint32_t(rect.height)}};
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_pass);
    const VkDescriptorSet current = bindings_.set(std::size_t(cur));
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &current, 0, nullptr);
    const gpu::LightSlicePush push{glm::vec4(glm::vec3(hp.axis), float(hp.offsets[i]))};
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    end_scope(cmd);
    ++frame.light_passes_drawn;
    if (frame.timer) frame.timer->end(cmd);
    cur = next;
  }
  last_written_ = cur;
  last_physical_ = physical;
  return {};
}

Result<Image> Translucent::read_light_buffer(vk::Context& ctx, vk::Commands& commands) {
  vk::Image& image = light_[last_written_];
  if (!image.get()) return make_error(ErrorCode::InvalidArgument, "no translucent render has run yet");
  const VkExtent3D e = image.extent();
  VKVOL_ASSIGN(vk::Buffer readback, vk::download_image(ctx, commands, image, vk::ImageUse::SampledFragment));
  Image light = texels_to_image(readback.mapped(), image.format(), int(e.width), int(e.height));
  // Stored as attenuation 1 − T, except the physical model's fluence.
  for (std::size_t i = 0; i < light.rgba.size(); ++i)
    if (!last_physical_ || i % 4 == 3) light.rgba[i] = 1.0f - light.rgba[i];
  return light;
}

}  // namespace vkvol::render
