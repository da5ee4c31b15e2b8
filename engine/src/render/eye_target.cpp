#include "render/eye_target.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "render/rendering_scope.h"
#include "scene/pixel_encoding.h"
#include "vk/check.h"
#include "vk/pipeline.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

VkFormat eye_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return VK_FORMAT_R8G8B8A8_UNORM;
    case Precision::Float16: return VK_FORMAT_R16G16B16A16_SFLOAT;
    case Precision::Float32: return VK_FORMAT_R32G32B32A32_SFLOAT;
    case Precision::Auto: break;  // made concrete before any format is asked (plan::choose_precision)
  }
  return VK_FORMAT_R16G16B16A16_SFLOAT;
}

Result<void> EyeTarget::ensure(vk::Context& ctx, int width, int height, VkFormat format) {
  if (image_.get() && width == width_ && height == height_ && format == image_.format()) return {};
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_2D;
  desc.format = format;
  desc.extent = {std::uint32_t(width), std::uint32_t(height), 1};
  // Sampled: the saturation pass reads its alpha.
  desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  desc.what = "eye buffer";
  mask_ = vk::Image();  // remade at the new size, its descriptor pointed at the new image
  VKVOL_ASSIGN(image_, vk::Image::create(ctx, desc));
  const VkDeviceSize bytes = VkDeviceSize(width) * VkDeviceSize(height) * vk::texel_bytes(format);
  VKVOL_ASSIGN(readback_, vk::Buffer::create(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::BufferKind::Readback,
                                             "eye readback buffer"));
  width_ = width;
  height_ = height;
  return {};
}

void EyeTarget::record_readback(VkCommandBuffer cmd) {
  vk::BarrierBatch to_src;
  to_src.transition(image_, vk::ImageUse::TransferSrc);
  to_src.record(cmd);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = image_.extent();
  vkCmdCopyImageToBuffer(cmd, image_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), 1, &region);
  vk::BarrierBatch to_host;
  to_host.buffer_to_host(readback_.get());
  to_host.record(cmd);
}

Image texels_to_image(const void* texels, VkFormat format, int width, int height) {
  Image out(width, height);
  const std::size_t n = out.rgba.size();
  switch (format) {
    case VK_FORMAT_R8G8B8A8_UNORM: {
      const auto* src = static_cast<const std::uint8_t*>(texels);
      for (std::size_t i = 0; i < n; ++i) out.rgba[i] = float(src[i]) / 255.0f;
      break;
    }
    case VK_FORMAT_R16G16B16A16_SFLOAT: {
      const auto* src = static_cast<const std::uint16_t*>(texels);
      for (std::size_t i = 0; i < n; ++i) out.rgba[i] = glm::unpackHalf1x16(src[i]);
      break;
    }
    default: std::memcpy(out.rgba.data(), texels, n * sizeof(float)); break;
  }
  return out;
}

void EyeTarget::composited_row(int y, glm::vec4 bg, float* out) const {
  const std::size_t n = std::size_t(width_) * 4, first = std::size_t(y) * n;
  switch (image_.format()) {
    case VK_FORMAT_R8G8B8A8_UNORM: {
      const auto* src = static_cast<const std::uint8_t*>(readback_.mapped()) + first;
      for (std::size_t i = 0; i < n; ++i) out[i] = float(src[i]) / 255.0f;
      break;
    }
    case VK_FORMAT_R16G16B16A16_SFLOAT: {
      const auto* src = static_cast<const std::uint16_t*>(readback_.mapped()) + first;
      for (std::size_t i = 0; i < n; ++i) out[i] = glm::unpackHalf1x16(src[i]);
      break;
    }
    default: std::memcpy(out, static_cast<const float*>(readback_.mapped()) + first, n * sizeof(float)); break;
  }
  // The techniques composite onto transparent black; the background goes under, in float, so
  // it costs no precision of the eye buffer and one rule serves front-to-back and back-to-front.
  if (bg != glm::vec4(0.0f))
    for (std::size_t i = 0; i < n; i += 4) {
      const float t = 1.0f - out[i + 3];
      for (int c = 0; c < 4; ++c) out[i + c] += t * bg[c];
    }
}

Result<void> EyeTarget::read(vk::Context& ctx, glm::dvec4 background, const PixelBuffer& out,
                             int supersample) const {
  VKVOL_TRY(readback_.invalidate(ctx));
  const int n = std::max(supersample, 1), width = width_ / n, height = height_ / n;
  if (out.width != width || out.height != height)
    return make_error(ErrorCode::Internal, "EyeTarget::read: the output's size is not the eye buffer's over the supersampling");
  const glm::vec4 bg(glm::dvec3(background) * background.a, background.a);
  std::vector<float> rendered(std::size_t(width_) * 4), row(std::size_t(width) * 4);
  // Output row y: the mean of n rendered rows' n×n blocks (premultiplied, so a plain mean).
  const auto output_row = [&](int y) {
    if (n == 1) return composited_row(y, bg, row.data());
    std::fill(row.begin(), row.end(), 0.0f);
    for (int r = 0; r < n; ++r) {
      composited_row(y * n + r, bg, rendered.data());
      for (int x = 0; x < width; ++x)
        for (int k = 0; k < n; ++k)
          for (int c = 0; c < 4; ++c) row[std::size_t(x) * 4 + c] += rendered[(std::size_t(x) * n + k) * 4 + c];
    }
    const float weight = 1.0f / float(n * n);
    for (float& v : row) v *= weight;
  };
  // Every value is checked before any is written, so a refused image leaves the caller's memory
  // as it was.
  for (int y = 0; y < height; ++y) {
    output_row(y);
    for (float v : row) {
      if (std::isinf(v)) {
        // Inputs are bounded (kMaxRadiance), but their products can still exceed the buffer's range.
        const bool half = image_.format() == VK_FORMAT_R16G16B16A16_SFLOAT;
        return make_error(ErrorCode::InvalidArgument,
                          std::string("the image overflowed the ") + (half ? "16f" : "32f") +
                              " eye buffer (largest value " + (half ? "65504" : "3.4e38") +
                              "): the scene is too bright for it; lower the light intensity or the background" +
                              (half ? ", or render with precision 32f" : ""));
      }
      if (std::isnan(v)) return make_error(ErrorCode::Internal, "the rendered image contains NaN; refusing to return it");
    }
  }
  for (int y = 0; y < height; ++y) {
    output_row(y);
    write_pixel_row(out, y, row.data());
  }
  return {};
}

Result<Image> EyeTarget::read(vk::Context& ctx, glm::dvec4 background, int supersample) const {
  const int n = std::max(supersample, 1);
  Image image(width_ / n, height_ / n);
  PixelBuffer out{image.rgba.data(), PixelFormat::RgbaFloat32, image.width, image.height, 0};
  VKVOL_TRY(read(ctx, background, out, n));
  return image;
}

}  // namespace vkvol::render

namespace vkvol::render {

VkFormat termination_mask_format(vk::Context& ctx) {
  for (VkFormat f : {VK_FORMAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D32_SFLOAT_S8_UINT}) {
    VkFormatProperties props{};
    vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), f, &props);
    if (props.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) return f;
  }
  return VK_FORMAT_UNDEFINED;
}

Result<void> EyeTarget::ensure_termination_mask(vk::Context& ctx) {
  if (mask_.get()) return {};
  const VkFormat format = termination_mask_format(ctx);
  if (format == VK_FORMAT_UNDEFINED)
    return make_error(ErrorCode::Unsupported,
                      "early ray termination: the device supports no stencil attachment format (S8_UINT, "
                      "D24_UNORM_S8_UINT, D32_SFLOAT_S8_UINT); set termination_opacity to 1");
  vk::ImageDesc desc;
  desc.format = format;
  desc.extent = {std::uint32_t(width_), std::uint32_t(height_), 1};
  desc.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  desc.what = "termination mask";
  VKVOL_ASSIGN(mask_, vk::Image::create(ctx, desc));
  if (!saturation_pipeline_.get() || saturation_format_ != format) {
    VKVOL_ASSIGN(sampler_, vk::create_linear_clamp_sampler(ctx));
    const VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                               VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VKVOL_ASSIGN(saturation_set_, vk::create_descriptor_sets(ctx, {&binding, 1}));
    const VkDescriptorSetLayout set_layout = saturation_set_.layout.get();
    const VkPushConstantRange push{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(float)};
    VKVOL_ASSIGN(saturation_layout_, vk::create_pipeline_layout(ctx, {&set_layout, 1}, {&push, 1}));
    VKVOL_ASSIGN(saturation_pipeline_,
                 vk::create_saturation_pipeline(ctx, shaders::fullscreen_vert(), shaders::saturation_frag(),
                                                saturation_layout_.get(), format));
    saturation_format_ = format;
  }
  vk::DescriptorWriter().sampled_image(0, sampler_.get(), image_.view()).update(ctx.device(), saturation_set_.sets[0]);
  return {};
}

void EyeTarget::record_saturation(VkCommandBuffer cmd, float threshold, VkRect2D rect) {
  vk::BarrierBatch to_saturation;
  to_saturation.transition(image_, vk::ImageUse::SampledFragment);
  to_saturation.transition(mask_, vk::ImageUse::StencilAttachment);
  to_saturation.record(cmd);
  begin_stencil_scope(cmd, mask_);
  vkCmdSetScissor(cmd, 0, 1, &rect);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, saturation_pipeline_.get());
  const VkDescriptorSet set = saturation_set_.sets[0];
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, saturation_layout_.get(), 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cmd, saturation_layout_.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(float), &threshold);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  end_scope(cmd);
}

}  // namespace vkvol::render
