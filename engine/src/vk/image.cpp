#include "vk/image.h"

#include <string>

#include "vk/check.h"

namespace vkvol::vk {
namespace {
std::string extent_text(VkExtent3D e) {
  return std::to_string(e.width) + "x" + std::to_string(e.height) + "x" + std::to_string(e.depth);
}
}  // namespace

Result<Image> Image::create(Context& ctx, const ImageDesc& desc) {
  const auto& limits = ctx.properties().limits;
  const std::uint32_t max_dim = desc.type == VK_IMAGE_TYPE_3D   ? limits.maxImageDimension3D
                                : desc.type == VK_IMAGE_TYPE_2D ? limits.maxImageDimension2D
                                                                : limits.maxImageDimension1D;
  if (desc.extent.width > max_dim || desc.extent.height > max_dim || desc.extent.depth > max_dim)
    return make_error(ErrorCode::DeviceLimit, std::string(desc.what) + " of " + extent_text(desc.extent) +
                                                  " exceeds the device's image dimension limit of " +
                                                  std::to_string(max_dim) + " (" + ctx.info().name + ")");
  VkImageFormatProperties fp{};
  const VkResult support = vkGetPhysicalDeviceImageFormatProperties(
      ctx.physical_device(), desc.format, desc.type, VK_IMAGE_TILING_OPTIMAL, desc.usage, 0, &fp);
  if (support == VK_ERROR_FORMAT_NOT_SUPPORTED)
    return make_error(ErrorCode::Unsupported,
                      std::string(desc.what) + ": format " + std::to_string(desc.format) + " is not supported");
  VKVOL_VK_CHECK(support);
  if (desc.extent.width > fp.maxExtent.width || desc.extent.height > fp.maxExtent.height ||
      desc.extent.depth > fp.maxExtent.depth)
    return make_error(ErrorCode::DeviceLimit, std::string(desc.what) + " of " + extent_text(desc.extent) +
                                                  " exceeds the format's limit of " + extent_text(fp.maxExtent));
  if (desc.layers > fp.maxArrayLayers)
    return make_error(ErrorCode::DeviceLimit, std::string(desc.what) + ": " + std::to_string(desc.layers) +
                                                  " layers exceed the device's limit of " +
                                                  std::to_string(fp.maxArrayLayers) + " array layers (" +
                                                  ctx.info().name + ")");

  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = desc.type;
  info.format = desc.format;
  info.extent = desc.extent;
  info.mipLevels = 1;
  info.arrayLayers = desc.layers;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage handle = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateImage(ctx.device(), &info, nullptr, &handle));
  Image img;
  img.image_ = Unique<VkImage>(ctx.device(), handle, vkDestroyImage);
  img.format_ = desc.format;
  img.extent_ = desc.extent;
  img.layers_ = desc.layers;

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx.device(), handle, &req);
  if (req.size > fp.maxResourceSize)
    return make_error(ErrorCode::DeviceLimit, std::string(desc.what) + " needs " + std::to_string(req.size) +
                                                  " bytes, over the device's maxResourceSize of " +
                                                  std::to_string(fp.maxResourceSize));
  VKVOL_ASSIGN(img.memory_, Memory::allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, desc.what));
  VKVOL_VK_CHECK(vkBindImageMemory(ctx.device(), handle, img.memory_.get(), 0));

  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = handle;
  view.viewType = desc.type == VK_IMAGE_TYPE_3D   ? VK_IMAGE_VIEW_TYPE_3D
                  : desc.type == VK_IMAGE_TYPE_1D ? VK_IMAGE_VIEW_TYPE_1D
                  : desc.layers > 1               ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                  : VK_IMAGE_VIEW_TYPE_2D;
  view.format = desc.format;
  view.subresourceRange = {aspect_of(desc.format), 0, 1, 0, desc.layers};
  VkImageView view_handle = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateImageView(ctx.device(), &view, nullptr, &view_handle));
  img.view_ = Unique<VkImageView>(ctx.device(), view_handle, vkDestroyImageView);
  return img;
}

std::size_t texel_bytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UNORM:
    case VK_FORMAT_S8_UINT: return 1;
    case VK_FORMAT_R16_UNORM:
    case VK_FORMAT_R16_SFLOAT: return 2;
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R8G8B8A8_UNORM: return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32_SFLOAT: return 12;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: return 0;
  }
}

VkImageAspectFlags aspect_of(VkFormat format) {
  switch (format) {
    case VK_FORMAT_S8_UINT: return VK_IMAGE_ASPECT_STENCIL_BIT;
    case VK_FORMAT_D16_UNORM_S8_UINT:
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT: return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_X8_D24_UNORM_PACK32:
    case VK_FORMAT_D32_SFLOAT: return VK_IMAGE_ASPECT_DEPTH_BIT;
    default: return VK_IMAGE_ASPECT_COLOR_BIT;
  }
}

Result<Unique<VkSampler>> create_linear_clamp_sampler(Context& ctx) {
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = VK_FILTER_LINEAR;
  info.minFilter = VK_FILTER_LINEAR;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.maxLod = 0.0f;
  VkSampler s = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateSampler(ctx.device(), &info, nullptr, &s));
  return Unique<VkSampler>(ctx.device(), s, vkDestroySampler);
}

}  // namespace vkvol::vk
