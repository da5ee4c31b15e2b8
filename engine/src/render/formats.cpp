#include "render/formats.h"

#include <utility>

namespace vkvol::render {
namespace {

constexpr std::pair<plan::TexelFormat, VkFormat> kFormats[] = {
    {plan::TexelFormat::R8Unorm, VK_FORMAT_R8_UNORM},
    {plan::TexelFormat::R16Unorm, VK_FORMAT_R16_UNORM},
    {plan::TexelFormat::R16Float, VK_FORMAT_R16_SFLOAT},
    {plan::TexelFormat::R32Float, VK_FORMAT_R32_SFLOAT},
    {plan::TexelFormat::Rgba8Unorm, VK_FORMAT_R8G8B8A8_UNORM},
    {plan::TexelFormat::Rgba16Float, VK_FORMAT_R16G16B16A16_SFLOAT},
    {plan::TexelFormat::Rgba32Float, VK_FORMAT_R32G32B32A32_SFLOAT},
    {plan::TexelFormat::S8Uint, VK_FORMAT_S8_UINT},
    {plan::TexelFormat::D24UnormS8Uint, VK_FORMAT_D24_UNORM_S8_UINT},
    {plan::TexelFormat::D32FloatS8Uint, VK_FORMAT_D32_SFLOAT_S8_UINT},
    {plan::TexelFormat::Rgb32Float, VK_FORMAT_R32G32B32_SFLOAT},
};

}  // namespace

VkFormat vk_format(plan::TexelFormat format) {
  for (const auto& [t, v] : kFormats)
    if (t == format) return v;
  return VK_FORMAT_UNDEFINED;
}

std::optional<plan::TexelFormat> texel_format(VkFormat format) {
  for (const auto& [t, v] : kFormats)
    if (v == format) return t;
  return std::nullopt;
}

Result<void> ensure_image(vk::Context& ctx, const plan::ResourceNeed& need, VkImageUsageFlags usage, vk::Image& image) {
  const VkFormat format = vk_format(need.format);
  const auto width = std::uint32_t(need.width), height = std::uint32_t(need.height);
  if (image.get() && image.extent().width == width && image.extent().height == height && image.format() == format)
    return {};
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_2D;
  desc.format = format;
  desc.extent = {width, height, 1};
  desc.usage = usage;
  desc.what = need.name.c_str();
  VKVOL_ASSIGN(image, vk::Image::create(ctx, desc));
  return {};
}

}  // namespace vkvol::render
