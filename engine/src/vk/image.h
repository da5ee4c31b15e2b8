// A VkImage with its memory and one view over all of it, and the use it is currently in.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>

#include "vk/barriers.h"
#include "vk/memory.h"

namespace vkvol::vk {

struct ImageDesc {
  VkImageType type = VK_IMAGE_TYPE_2D;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkExtent3D extent{1, 1, 1};
  std::uint32_t layers = 1;
  VkImageUsageFlags usage = 0;
  const char* what = "image";  // named in errors
};

class Image {
 public:
  Image() = default;
  // Fails with DeviceLimit (naming the limit and the size asked for) when the device cannot
  // create an image of this format and extent.
  static Result<Image> create(Context& ctx, const ImageDesc& desc);

  VkImage get() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  VkFormat format() const { return format_; }
  VkExtent3D extent() const { return extent_; }
  std::uint32_t layers() const { return layers_; }
  VkDeviceSize memory_size() const { return memory_.size(); }

  ImageUse use() const { return use_; }
  void set_use(ImageUse use) { use_ = use; }  // only BarrierBatch should call this

 private:
  Unique<VkImage> image_;
  Memory memory_;
  Unique<VkImageView> view_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent3D extent_{};
  std::uint32_t layers_ = 1;
  ImageUse use_ = ImageUse::Undefined;
};

// Bytes per texel of the formats vkvol creates (volume, table, eye and light buffers).
std::size_t texel_bytes(VkFormat format);
// The aspects of a format: colour, or the depth and/or stencil it has (views and barriers).
VkImageAspectFlags aspect_of(VkFormat format);

// Linear-filtering, clamp-to-edge sampler: the GPU side of Volume::sample_voxel and
// TransferTable::lookup.
Result<Unique<VkSampler>> create_linear_clamp_sampler(Context& ctx);

}  // namespace vkvol::vk
