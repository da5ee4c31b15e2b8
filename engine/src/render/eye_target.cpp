#include "render/eye_target.h"

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>

namespace vkvol::render {

VkFormat eye_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return VK_FORMAT_R8G8B8A8_UNORM;
    case Precision::Float16: return VK_FORMAT_R16G16B16A16_SFLOAT;
    case Precision::Float32: return VK_FORMAT_R32G32B32A32_SFLOAT;
  }
  return VK_FORMAT_R16G16B16A16_SFLOAT;
}

Result<void> EyeTarget::ensure(vk::Context& ctx, int width, int height, VkFormat format) {
  if (image_.get() && width == width_ && height == height_ && format == image_.format()) return {};
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_2D;
  desc.format = format;
  desc.extent = {std::uint32_t(width), std::uint32_t(height), 1};
  desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  desc.what = "eye buffer";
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

Result<Image> EyeTarget::read(vk::Context& ctx, glm::dvec4 background) const {
  VKVOL_TRY(readback_.invalidate(ctx));
  Image out = texels_to_image(readback_.mapped(), image_.format(), width_, height_);
  const std::size_t n = out.rgba.size();
  // The techniques composite onto transparent black; the background goes under, in float, so
  // it costs no precision of the eye buffer and one rule serves front-to-back and back-to-front.
  const glm::vec4 bg(glm::dvec3(background) * background.a, background.a);
  if (bg != glm::vec4(0.0f))
    for (std::size_t i = 0; i < n; i += 4) {
      const float t = 1.0f - out.rgba[i + 3];
      for (int c = 0; c < 4; ++c) out.rgba[i + c] += t * bg[c];
    }
  for (float v : out.rgba)
    if (!std::isfinite(v))
      return make_error(ErrorCode::Internal, "the rendered image contains NaN or Inf; refusing to return it");
  return out;
}

}  // namespace vkvol::render
