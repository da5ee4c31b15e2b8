#include "render/translucent.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <tuple>

#include "render/early_termination.h"
#include "render/fragment_count.h"
#include "render/half_angle.h"
#include "render/rendering_scope.h"
#include "slicing/half_angle.h"
#include "vk/check.h"
#include "vk/upload.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

VkFormat translucent_light_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return VK_FORMAT_R8G8B8A8_UNORM;
    case Precision::Float16: return VK_FORMAT_R16G16B16A16_SFLOAT;
    case Precision::Float32: return VK_FORMAT_R32G32B32A32_SFLOAT;
  }
  return VK_FORMAT_R16G16B16A16_SFLOAT;
}

double blur_variance_per_slice(const IndirectLight& indirect, double light_path) {
  const double t = std::tan(glm::radians(0.5 * indirect.blur_angle_deg));
  if (!(t > 0.0)) return 0.0;
  if (indirect.rule == BlurRule::PerSlice) {
    const double r = indirect.blur_reference_distance * t;
    return 0.25 * r * r;
  }
  return indirect.blur_reference_distance * t * t * light_path;
}

VkRect2D light_region(const glm::dmat4& light_view_proj, const Box& box, std::uint32_t width, std::uint32_t height,
                      double total_variance_texels) {
  glm::dvec2 lo(1e30), hi(-1e30);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p{(c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y,
                       (c & 4) ? box.max.z : box.min.z};
    const glm::dvec4 clip = light_view_proj * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0)) return {{0, 0}, {width, height}};  // behind a point light: all of it
    const glm::dvec2 uv = (glm::dvec2(clip) / clip.w * 0.5 + 0.5) * glm::dvec2(width, height);
    lo = glm::min(lo, uv);
    hi = glm::max(hi, uv);
  }
  const double margin = 2.0 + std::ceil(4.0 * std::sqrt(std::max(total_variance_texels, 0.0)));
  const auto x0 = std::uint32_t(std::clamp(std::floor(lo.x - margin), 0.0, double(width)));
  const auto y0 = std::uint32_t(std::clamp(std::floor(lo.y - margin), 0.0, double(height)));
  const auto x1 = std::uint32_t(std::clamp(std::ceil(hi.x + margin), 0.0, double(width)));
  const auto y1 = std::uint32_t(std::clamp(std::ceil(hi.y + margin), 0.0, double(height)));
  if (x1 <= x0 || y1 <= y0) return {{0, 0}, {0, 0}};
  return {{std::int32_t(x0), std::int32_t(y0)}, {x1 - x0, y1 - y0}};
}

Result<Translucent> Translucent::create(vk::Context& ctx) {
  Translucent t;
  VKVOL_ASSIGN(t.sampler_, vk::create_linear_clamp_sampler(ctx));
  constexpr VkShaderStageFlags frag = VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | frag, nullptr},
      {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
      {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
      {5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
  };
  VKVOL_ASSIGN(t.descriptors_, vk::create_descriptor_sets(ctx, bindings, 2));
  const VkDescriptorSetLayout set_layout = t.descriptors_.layout.get();
  const VkPushConstantRange push{frag, 0, sizeof(gpu::LightSlicePush)};
  VKVOL_ASSIGN(t.layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {&push, 1}));
  VKVOL_ASSIGN(t.params_, vk::Buffer::create(ctx, sizeof(gpu::TranslucentParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             vk::BufferKind::Dynamic, "translucency parameters"));
  return t;
}

Result<void> Translucent::ensure_light_buffers(vk::Context& ctx, std::uint32_t width, std::uint32_t height,
                                               VkFormat format) {
  if (light_[0].get() && light_[0].extent().width == width && light_[0].extent().height == height &&
      light_[0].format() == format)
    return {};
  for (auto& image : light_) {
    vk::ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_2D;
    desc.format = format;
    desc.extent = {width, height, 1};
    desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    desc.what = "translucency light buffer";
    VKVOL_ASSIGN(image, vk::Image::create(ctx, desc));
  }
  return {};
}

Result<VkPipeline> Translucent::eye_pipeline(vk::Context& ctx, VkFormat format, vk::Blend blend, bool surface,
                                             VkFormat mask_format) {
  const auto key = std::make_tuple(format, blend, surface, mask_format);
  if (auto it = eye_pipelines_.find(key); it != eye_pipelines_.end()) return it->second.get();
  const VkBool32 surface_on = surface ? VK_TRUE : VK_FALSE;
  const VkSpecializationMapEntry entry{0, 0, sizeof(VkBool32)};
  const VkSpecializationInfo specialization{1, &entry, sizeof(VkBool32), &surface_on};
  vk::SlicePipelineDesc desc;
  desc.vertex_spirv = shaders::slice_half_eye_vert();
  desc.fragment_spirv = shaders::translucent_eye_frag();
  desc.layout = layout_.get();
  desc.color_format = format;
  desc.blend = blend;
  desc.fragment_specialization = &specialization;
  desc.stencil_format = mask_format;
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, desc));
  const VkPipeline handle = pipeline.get();
  eye_pipelines_.emplace(key, std::move(pipeline));
  return handle;
}

Result<VkPipeline> Translucent::light_pipeline(vk::Context& ctx, VkFormat format) {
  if (auto it = light_pipelines_.find(format); it != light_pipelines_.end()) return it->second.get();
  VKVOL_ASSIGN(auto pipeline, vk::create_fullscreen_pipeline(ctx, shaders::fullscreen_vert(),
                                                             shaders::translucent_light_frag(), layout_.get(), format));
  const VkPipeline handle = pipeline.get();
  light_pipelines_.emplace(format, std::move(pipeline));
  return handle;
}

Result<void> Translucent::record(Frame& frame, TransferTexture& indirect_table, GradientVolume* gradient) {
  if (frame.lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument, "the translucent technique needs exactly one light (got " +
                                                      std::to_string(frame.lights.size()) + ")");
  vk::Context& ctx = frame.ctx;
  const VkCommandBuffer cmd = frame.cmd;
  const Light& light = frame.lights[0];
  const RenderSettings& settings = frame.settings;
  const TransferFunction& tf = *frame.tf;
  const Box box = frame.volume.bounds();
  const Box& draw_box = frame.draw_box;  // polygons are clipped to the visible data (tight proxy geometry)

  const glm::dvec3 light_dir = slicing::light_travel_direction(light, box);
  const slicing::HalfAngleSlicing plan = slicing::plan_half_angle_slices(
      box, frame.camera.view_dir(), light_dir, settings.slices, settings.sample_distance_world);
  const slicing::SliceTriangles slices = slicing::triangulate_planes(frame.draw_region(), plan.axis, plan.offsets);
  frame.slices_drawn = static_cast<int>(plan.offsets.size());
  frame.slice_spacing_world = plan.spacing_world;

  const auto light_w = std::uint32_t(settings.light_buffer_width > 0 ? settings.light_buffer_width : settings.width);
  const auto light_h = std::uint32_t(settings.light_buffer_height > 0 ? settings.light_buffer_height : settings.height);
  VKVOL_TRY(ensure_light_buffers(ctx, light_w, light_h, translucent_light_format(settings.precision)));
  const bool surface = gradient != nullptr;
  assert((plan.eye_front_to_back || !frame.early_termination) && "the plan terminates front-to-back eye passes only");
  VKVOL_ASSIGN(EarlyTermination termination, EarlyTermination::start(frame, draw_box));
  VKVOL_ASSIGN(VkPipeline eye, eye_pipeline(ctx, frame.eye.image().format(),
                                            plan.eye_front_to_back ? vk::Blend::Under : vk::Blend::Over, surface,
                                            termination.mask_format()));
  VKVOL_ASSIGN(VkPipeline light_pass, light_pipeline(ctx, light_[0].format()));

  const CameraMatrices light_m = slicing::light_matrices(light, box);
  const double light_extent = light.type == LightType::Directional ? 2.0 * 0.5 * box.diagonal() * 1.01 : box.diagonal();
  const double texel_world = light_extent / double(std::min(light_w, light_h));
  const double light_path = plan.spacing_world / std::max(std::abs(glm::dot(plan.axis, light_dir)), 1e-4);
  const double variance = blur_variance_per_slice(tf.indirect, light_path);
  const double variance_per_slice_texels = variance / (texel_world * texel_world);

  gpu::TranslucentParams params{};
  params.base = half_angle_params(frame, light, light_dir, plan, light_m.view_proj);
  params.inv_light_view_proj = glm::mat4(light_m.inv_view_proj);
  // Grown by a light texel so silhouette texels are attenuated (see half_angle.cpp).
  params.grown_box_min = glm::vec4(glm::vec3(draw_box.min - glm::dvec3(1.5 * texel_world)), 0.0f);
  params.grown_box_max = glm::vec4(glm::vec3(draw_box.max + glm::dvec3(1.5 * texel_world)), 0.0f);
  params.light_texel = glm::vec4(1.0f / float(light_w), 1.0f / float(light_h), float(variance_per_slice_texels), 0.0f);
  params.surface = glm::vec4(float(tf.surface.weight), float(tf.surface.gradient_low), float(tf.surface.gradient_high),
                             float(tf.surface.shininess));
  params.surface_specular = glm::vec4(float(tf.surface.specular), 0.0f, 0.0f, 0.0f);

  std::memcpy(params_.mapped(), &params, sizeof(params));
  VKVOL_TRY(params_.flush(ctx));
  VKVOL_TRY(vk::Buffer::write_dynamic(ctx, vertices_, slices.vertices.data(),
                                      slices.vertices.size() * sizeof(glm::vec3), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                                      "slice vertices"));

  // Two sets that differ only in which light buffer is `cur`: no descriptor updates per slice.
  // Without surfaces the gradient binding is unused; the volume fills it so the set is complete.
  const VkImageView gradient_view = gradient ? gradient->image().view() : frame.volume.image().view();
  for (int k = 0; k < 2; ++k)
    vk::DescriptorWriter()
        .sampled_image(0, sampler_.get(), frame.volume.image().view())
        .sampled_image(1, sampler_.get(), frame.table.image().view())
        .uniform_buffer(2, params_.get(), sizeof(gpu::TranslucentParams))
        .sampled_image(3, sampler_.get(), light_[k].view())
        .sampled_image(4, sampler_.get(), indirect_table.image().view())
        .sampled_image(5, sampler_.get(), gradient_view)
        .update(ctx.device(), descriptors_.sets[std::size_t(k)]);

  const VkPipelineLayout layout = layout_.get();
  const VkBuffer vb = vertices_.get();
  const std::vector<VkDescriptorSet>& sets = descriptors_.sets;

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
  // Both start fully lit (no attenuation, A = 0): light passes write only the light's view of the
  // data (`region`), and outside it both buffers keep this value.
  for (const vk::Image& buffer : light_) {
    begin_scope(cmd, buffer, VK_ATTACHMENT_LOAD_OP_CLEAR);
    end_scope(cmd);
  }
  const VkRect2D region = light_region(light_m.view_proj, draw_box, light_w, light_h,
                                       variance_per_slice_texels * double(plan.offsets.size()));
  begin_scope(cmd, frame.eye.image(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}, termination.mask());
  end_scope(cmd);

  // Eye fragments from the slice polygons; every light pass shades the whole scissor region.
  frame.fragments = projected_pixels(slices.vertices, frame.matrices.view_proj, settings.width, settings.height) +
                    double(region.extent.width) * double(region.extent.height) *
                        double(plan.offsets.empty() ? 0 : plan.offsets.size() - 1);
  int cur = 0;
  const std::size_t n = plan.offsets.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Eye pass: slice i lit by the light in `cur` (what passed slices 0..i−1).
    vk::BarrierBatch to_eye;
    to_eye.transition(light_[cur], vk::ImageUse::SampledFragment);
    to_eye.transition(frame.eye.image(), vk::ImageUse::ColorAttachment);  // orders blends across scopes
    termination.to_eye_pass(to_eye);
    to_eye.record(cmd);
    if (frame.timer) frame.timer->begin(cmd, PassKind::Eye);
    draw_in_scope(cmd, frame.eye.image(), {eye, layout, sets[cur], vb, slices.first[i], slices.count[i]},
                  termination.mask());
    if (frame.timer) frame.timer->end(cmd);
    termination.after_eye_pass(cmd, i + 1 < n);  // every few slices: stop the saturated pixels
    if (i + 1 == n) break;  // nothing reads the light after the last slice

    // Light pass: cur → next through slice i; then the two swap roles.
    const int next = 1 - cur;
    vk::BarrierBatch to_light;
    to_light.transition(light_[next], vk::ImageUse::ColorAttachment);  // kept outside `region`
    to_light.record(cmd);
    if (frame.timer) frame.timer->begin(cmd, PassKind::Light);
    begin_scope(cmd, light_[next], VK_ATTACHMENT_LOAD_OP_LOAD);
    vkCmdSetScissor(cmd, 0, 1, &region);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_pass);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &sets[cur], 0, nullptr);
    const gpu::LightSlicePush push{glm::vec4(glm::vec3(plan.axis), float(plan.offsets[i]))};
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    end_scope(cmd);
    ++frame.light_passes_drawn;
    if (frame.timer) frame.timer->end(cmd);
    cur = next;
  }
  last_written_ = cur;
  return {};
}

Result<Image> Translucent::read_light_buffer(vk::Context& ctx, vk::Commands& commands) {
  vk::Image& image = light_[last_written_];
  if (!image.get()) return make_error(ErrorCode::InvalidArgument, "no translucent render has run yet");
  const VkExtent3D e = image.extent();
  VKVOL_ASSIGN(vk::Buffer readback, vk::download_image(ctx, commands, image, vk::ImageUse::SampledFragment));
  Image light = texels_to_image(readback.mapped(), image.format(), int(e.width), int(e.height));
  for (float& v : light.rgba) v = 1.0f - v;  // stored as attenuation 1 − T
  return light;
}

}  // namespace vkvol::render
