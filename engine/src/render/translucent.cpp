#include "render/translucent.h"

#include <cstring>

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
  // Bindings 3-6: the light buffer read, the indirect extinction table, the gradient volume, a
  // brick's light samples; one set per light buffer.
  VKVOL_ASSIGN(t.bindings_, TechniqueBindings::create(ctx, {.extra_textures = 4,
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
  // A brick's frames share the light samples kept on the device: its light-only frame writes its
  // own, its eye frame's light passes read them all. Other frames bind a stand-in.
  const std::size_t n = hp.offsets.size();
  bool fresh = false;
  if (plan.brick) {
    if (light_[0].format() != VK_FORMAT_R32G32B32A32_SFLOAT)
      return make_error(ErrorCode::InvalidArgument, "a brick's translucent frame needs 32f precision");
    VKVOL_TRY(ensure_samples(ctx, lv.width, lv.height, int(std::max<std::size_t>(n, 2)), fresh));
    if (fresh && !plan.light_only)
      return make_error(ErrorCode::InvalidArgument, "no light samples for this brick's frame: the bricks' light-only "
                                                    "frames have not run (vkvol/bricks.h)");
  } else if (!samples_.get()) {
    VKVOL_TRY(ensure_samples(ctx, 1, 1, 2, fresh));
  }
  const bool surface = gradient != nullptr;
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, plan));
  const VkPipelineLayout layout = bindings_.layout.get();
  const FragmentConstants constants(frame, plan, surface);  // surface shading, clip half-spaces
  const VkSpecializationInfo specialization = constants.info();
  // The light pass samples the medium over its slice's footprint and only blurs around it.
  const FragmentConstants sampling_constants(frame, plan, false), blurring_constants(frame, plan, true);
  const VkSpecializationInfo sampling_specialization = sampling_constants.info(),
                             blurring_specialization = blurring_constants.info();
  vk::SlicePipelineDesc eye_desc;
  eye_desc.vertex_spirv = shaders::slice_half_eye_vert();
  eye_desc.fragment_spirv = shaders::translucent_eye_frag();
  eye_desc.layout = layout;
  eye_desc.color_format = frame.eye.image().format();
  eye_desc.blend = hp.eye_front_to_back ? vk::Blend::Under : vk::Blend::Over;
  eye_desc.fragment_specialization = &specialization;
  eye_desc.stencil_format = termination.mask_format();
  VKVOL_ASSIGN(VkPipeline eye, frame.pipelines.slice(ctx, eye_desc));
  VKVOL_ASSIGN(VkPipeline sampling_pass, frame.pipelines.fullscreen(ctx, shaders::translucent_light_vert(),
                                                                     shaders::translucent_light_frag(), layout,
                                                                     light_[0].format(), &sampling_specialization));
  VKVOL_ASSIGN(VkPipeline blur_pass, frame.pipelines.fullscreen(ctx, shaders::translucent_light_vert(),
                                                                 shaders::translucent_light_frag(), layout,
                                                                 light_[0].format(), &blurring_specialization));

  gpu::TranslucentParams params{};
  VKVOL_ASSIGN(params.base, half_angle_params(frame, plan));
  params.inv_light_view_proj = glm::mat4(lv.matrices.inv_view_proj);
  // Grown by a light texel so silhouette texels are attenuated (see half_angle.cpp).
  params.grown_box_min = glm::vec4(glm::vec3(draw_box.min - glm::dvec3(lv.grow_world)), 0.0f);
  params.grown_box_max = glm::vec4(glm::vec3(draw_box.max + glm::dvec3(lv.grow_world)), 0.0f);
  // w: the physical indirect model's escape rate outside the medium (that model is specialization
  // constant 7: a uniform switch made llvmpipe run both models' code, 1.5x the frame).
  const bool physical = frame.tf && frame.tf->indirect.model == IndirectModel::Physical;
  params.blur_taps = glm::vec4(float(lv.blur_tap_weight), float(physical ? lv.blur_tap_distance : lv.blur_tap_offset),
                               0.0f, physical ? float(diffusion::escape_rate(frame.table_data)) : 0.0f);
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
        .sampled_image(6, sampler, samples_.view())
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
  if (fresh && plan.light_only) start.transition_discarding(samples_, vk::ImageUse::TransferDst);
  start.record(cmd);
  if (fresh && plan.light_only) {
    // No brick has written its samples yet: zeros, which the sum over ranks keeps exact.
    const VkClearColorValue zero{{0.0f, 0.0f, 0.0f, 0.0f}};
    const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, samples_.layers()};
    vkCmdClearColorImage(cmd, samples_.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &all);
  }
  vk::BarrierBatch samples_ready;
  samples_ready.transition(samples_, vk::ImageUse::SampledFragment);
  samples_ready.record(cmd);
  if (plan.light_only) return record_samples(frame, plan, layout, &specialization, bindings_.set(0));
  // Both start fully lit (no attenuation, A = 0). Light pass i draws only the texels passes 0..i
  // can have changed (the plan's pass rectangles); outside them the buffer it writes holds the
  // right value already, since the two buffers differ only where the last pass changed texels.
  for (const vk::Image& buffer : light_) {
    begin_scope(cmd, buffer, VK_ATTACHMENT_LOAD_OP_CLEAR);
    end_scope(cmd);
  }
  begin_scope(cmd, frame.eye.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);

  VkRect2D eye_rect;
  const VkRect2D* eye_scissor = brick_scissor(plan, plan.brick_eye_rect, eye_rect);
  int cur = 0;
  // A brick draws its eye passes on the slices that meet it, and no light passes after its last:
  // light pass i then draws only the texels the brick's later eye passes can depend on, its light
  // window grown by the blur's reach once per slice still to come (the rest is never read).
  const std::size_t first_eye = plan.brick ? std::size_t(plan.brick_first_slice) : 0;
  const std::size_t end_eye = !plan.brick                  ? n
                              : plan.brick_slice_count > 0 ? first_eye + std::size_t(plan.brick_slice_count)
                                                           : 0;  // no slice meets it: nothing to draw
  const int reach = lv.blur_tap_weight > 0.0 ? lv.blur_tap_offset + 1 : 0;  // +1: fractional taps filter
  for (std::size_t i = 0; i < end_eye; ++i) {
    VKVOL_TRY(frame.slice_done(i, n));
    cmd = frame.cmd;
    if (i >= first_eye) {
      // Eye pass: slice i lit by the light in `cur` (what passed slices 0..i−1).
      vk::BarrierBatch to_eye;
      to_eye.transition(light_[cur], vk::ImageUse::SampledFragment);
      to_eye.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);  // orders blends across scopes
      termination.to_eye_pass(to_eye);
      to_eye.record(cmd);
      if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
      draw_in_scope(cmd, frame.eye.image(),
                    {eye, layout, bindings_.set(std::size_t(cur)), vb, slices.first[i], slices.count[i], eye_scissor},
                    termination.mask());
      if (frame.timer) frame.timer->end(cmd);
      termination.after_eye_pass(cmd, i + 1 < n);  // every few slices: stop the saturated pixels
    }
    // Nothing reads the light after the last slice, nor a dark light's (its radiance is zero).
    if (i + 1 >= end_eye || !plan.light_passes) continue;

    // Light pass: read → next through slice i; then the two swap roles, drawn or not (a skipped
    // pass leaves `next` two passes old only where both buffers are still unattenuated).
    const int read = cur, next = 1 - cur;
    cur = next;
    slicing::PixelRect rect = lv.pass_rects[i];
    if (plan.brick) {
      const long grow = long(reach) * long(end_eye - i - 2);
      rect = slicing::intersection(rect, slicing::grown(plan.brick_light_rect, int(std::min(grow, long(1) << 20))));
    }
    if (rect.area() <= 0.0) continue;
    vk::BarrierBatch to_light;
    to_light.transition(light_[read], vk::ImageUse::SampledFragment);  // the eye pass's already, unless skipped
    to_light.transition(light_[next], vk::ImageUse::ColorAttachment);  // kept outside the pass rectangle
    to_light.record(cmd);
    if (frame.timer) frame.timer->begin(cmd, PassKind::Light);
    begin_scope(cmd, light_[next], VK_ATTACHMENT_LOAD_OP_LOAD);
    const VkDescriptorSet current = bindings_.set(std::size_t(read));
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &current, 0, nullptr);
    const gpu::LightSlicePush push{glm::vec4(glm::vec3(hp.axis), float(hp.offsets[i])), glm::vec4(float(i), 0, 0, 0)};
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    const auto draw = [&](VkPipeline pipeline, const slicing::PixelRect& r) {
      if (r.area() <= 0.0) return;
      const VkRect2D scissor{{r.x, r.y}, {std::uint32_t(r.width), std::uint32_t(r.height)}};
      vkCmdSetScissor(cmd, 0, 1, &scissor);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
      vkCmdDraw(cmd, 3, 1, 0, 0);
    };
    const slicing::PixelRect footprint = slicing::intersection(rect, lv.pass_footprints[i]);
    draw(sampling_pass, footprint);
    for (const slicing::PixelRect& around : slicing::outside(rect, footprint)) draw(blur_pass, around);
    end_scope(cmd);
    ++frame.light_passes_drawn;
    if (frame.timer) frame.timer->end(cmd);
  }
  last_written_ = cur;
  last_physical_ = physical;
  return {};
}

Result<void> Translucent::record_samples(Frame& frame, const plan::FramePlan& plan, VkPipelineLayout layout,
                                         const VkSpecializationInfo* specialization, VkDescriptorSet set) {
  vk::Context& ctx = frame.ctx;
  const plan::LightView& lv = plan.light_view;
  const slicing::PixelRect& window = plan.brick_light_rect;
  VKVOL_TRY(ensure_image(ctx, *plan.resource(plan::Resource::LightSamplesSlice),
                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, samples_scratch_));
  VKVOL_ASSIGN(VkPipeline samples_pass, frame.pipelines.fullscreen(ctx, shaders::translucent_light_vert(),
                                                                    shaders::translucent_samples_frag(), layout,
                                                                    samples_scratch_.format(), specialization));
  // Light pass i samples the plane of slice i at the texels of its pass rectangle; the last slice
  // has none.
  const std::size_t n = plan.half_angle.offsets.size();
  for (std::size_t i = 0; i + 1 < n && plan.light_passes; ++i) {
    VKVOL_TRY(frame.slice_done(i, n));
    VkCommandBuffer cmd = frame.cmd;
    const slicing::PixelRect rect = slicing::intersection(lv.pass_rects[i], window);
    if (rect.area() <= 0.0) continue;
    vk::BarrierBatch to_draw;
    to_draw.transition_discarding(samples_scratch_, vk::ImageUse::ColorAttachment);
    to_draw.record(cmd);
    begin_scope(cmd, samples_scratch_, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    const VkRect2D scissor{{rect.x, rect.y}, {std::uint32_t(rect.width), std::uint32_t(rect.height)}};
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, samples_pass);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
    const gpu::LightSlicePush push{glm::vec4(glm::vec3(plan.half_angle.axis), float(plan.half_angle.offsets[i])),
                                   glm::vec4(float(i), 0, 0, 0)};
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    end_scope(cmd);
    // The rectangle into layer i: the other bricks' texels in it come back as they were.
    copy_rect_to_layer(cmd, samples_scratch_, rect, samples_, std::uint32_t(i), {rect.x, rect.y});
    vk::BarrierBatch after;
    after.transition(samples_, vk::ImageUse::SampledFragment);
    after.record(cmd);
  }
  // Nothing drawn into the eye buffer; leave it as a frame does (ColorAttachment) for the readback.
  return {};
}

Result<void> Translucent::ensure_samples(vk::Context& ctx, int width, int height, int layers, bool& fresh) {
  const VkExtent3D e = samples_.extent();
  fresh = false;
  if (samples_.get() && int(e.width) == width && int(e.height) == height && samples_.layers() == std::uint32_t(layers))
    return {};
  vk::ImageDesc desc;
  desc.format = VK_FORMAT_R32_SFLOAT;
  desc.extent = {std::uint32_t(width), std::uint32_t(height), 1};
  desc.layers = std::uint32_t(layers);  // two at least: the shaders read an array
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  desc.what = "light samples";
  samples_ = vk::Image();  // free the old one first
  VKVOL_ASSIGN(samples_, vk::Image::create(ctx, desc));
  fresh = true;
  return {};
}

Result<LightSamples> Translucent::read_samples(vk::Context& ctx, vk::Commands& commands) {
  if (!samples_.get() || samples_.layers() < 2 || samples_.extent().width < 2)
    return make_error(ErrorCode::InvalidArgument, "no brick's light samples have been drawn");
  const VkExtent3D e = samples_.extent();
  LightSamples samples{int(e.width), int(e.height), int(samples_.layers()), {}};
  const std::size_t layer_values = std::size_t(e.width) * e.height;
  samples.coordinates.resize(layer_values * samples_.layers());
  // A slab at a time: the host holds the samples once, not twice.
  VKVOL_TRY(vk::download_image_slabs(
      ctx, commands, samples_,
      [&](int z0, int, std::span<const std::byte> src) {
        std::memcpy(samples.coordinates.data() + std::size_t(z0) * layer_values, src.data(), src.size());
      },
      vk::ImageUse::SampledFragment));
  return samples;
}

Result<void> Translucent::set_samples(vk::Context& ctx, vk::Commands& commands, const LightSamples& samples) {
  const std::size_t values = std::size_t(samples.width) * std::size_t(samples.height) * std::size_t(samples.layers);
  if (samples.width < 1 || samples.height < 1 || samples.layers < 2 || samples.coordinates.size() != values)
    return make_error(ErrorCode::InvalidArgument, "light samples need width x height x layers (>= 2) values");
  bool fresh = false;
  VKVOL_TRY(ensure_samples(ctx, samples.width, samples.height, samples.layers, fresh));
  const std::size_t layer_values = std::size_t(samples.width) * std::size_t(samples.height);
  return vk::upload_image_slabs(
      ctx, commands, samples_,
      [&](int z0, int, std::span<std::byte> dst) {
        std::memcpy(dst.data(), samples.coordinates.data() + std::size_t(z0) * layer_values, dst.size());
      },
      vk::ImageUse::SampledFragment);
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
