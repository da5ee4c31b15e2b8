#include "vk/upload.h"

#include <algorithm>
#include <cstring>

#include "vk/buffer.h"

namespace vkvol::vk {
namespace {

// An image cut into slabs of whole slices: depth slices of a 3D image or the layers of an array
// (one of the two is 1), as many per slab as `buffer_bytes` holds.
struct Slabs {
  VkExtent3D extent;
  std::size_t slice_bytes;
  bool layered;
  int slices, per_slab;

  Slabs(const Image& image, std::size_t buffer_bytes)
      : extent(image.extent()),
        slice_bytes(std::size_t(extent.width) * extent.height * texel_bytes(image.format())),
        layered(extent.depth == 1),
        slices(layered ? int(image.layers()) : int(extent.depth)),
        per_slab(std::clamp(int(buffer_bytes / std::max<std::size_t>(slice_bytes, 1)), 1, slices)) {}

  // The copy of slices [z0, z1) to or from a buffer holding just them.
  VkBufferImageCopy region(int z0, int z1) const {
    VkBufferImageCopy r{};
    const std::uint32_t count = std::uint32_t(z1 - z0);
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, layered ? std::uint32_t(z0) : 0u, layered ? count : 1u};
    r.imageOffset = {0, 0, layered ? 0 : z0};
    r.imageExtent = {extent.width, extent.height, layered ? 1u : count};
    return r;
  }
};

}  // namespace

Result<void> upload_image(Context& ctx, Commands& commands, Image& image, std::span<const std::byte> texels,
                          ImageUse final_use) {
  // One slab holding every slice: a single copy from one staging buffer.
  const auto copy = [&](int z0, int z1, std::span<std::byte> dst) {
    const std::size_t slice_bytes = dst.size() / std::size_t(z1 - z0);
    std::memcpy(dst.data(), texels.data() + std::size_t(z0) * slice_bytes, dst.size());
  };
  return upload_image_slabs(ctx, commands, image, copy, final_use, texels.size());
}

Result<void> upload_image_slabs(Context& ctx, Commands& commands, Image& image, const SlabFill& fill,
                                ImageUse final_use, std::size_t staging_bytes) {
  const Slabs slabs(image, staging_bytes);
  VKVOL_ASSIGN(Buffer staging, Buffer::create(ctx, slabs.slice_bytes * std::size_t(slabs.per_slab),
                                              VK_BUFFER_USAGE_TRANSFER_SRC_BIT, BufferKind::Staging, "staging buffer"));
  image.set_use(ImageUse::Undefined);  // the whole image is overwritten
  for (int z0 = 0; z0 < slabs.slices; z0 += slabs.per_slab) {
    const int z1 = std::min(slabs.slices, z0 + slabs.per_slab);
    // The previous slab's copy has completed (submit_and_wait), so the buffer is free to refill.
    fill(z0, z1, {static_cast<std::byte*>(staging.mapped()), slabs.slice_bytes * std::size_t(z1 - z0)});
    VKVOL_TRY(staging.flush(ctx));
    VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
    BarrierBatch to_dst;
    to_dst.transition(image, ImageUse::TransferDst);
    to_dst.record(cmd);
    const VkBufferImageCopy region = slabs.region(z0, z1);
    vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    if (z1 == slabs.slices) {
      BarrierBatch to_final;
      to_final.transition(image, final_use);
      to_final.record(cmd);
    }
    VKVOL_TRY(commands.submit_and_wait());
  }
  return {};
}

Result<void> download_image_slabs(Context& ctx, Commands& commands, Image& image, const SlabRead& read,
                                  ImageUse final_use, std::size_t readback_bytes) {
  const Slabs slabs(image, readback_bytes);
  VKVOL_ASSIGN(Buffer readback, Buffer::create(ctx, slabs.slice_bytes * std::size_t(slabs.per_slab),
                                               VK_BUFFER_USAGE_TRANSFER_DST_BIT, BufferKind::Readback, "image readback"));
  for (int z0 = 0; z0 < slabs.slices; z0 += slabs.per_slab) {
    const int z1 = std::min(slabs.slices, z0 + slabs.per_slab);
    VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
    BarrierBatch to_src;
    to_src.transition(image, ImageUse::TransferSrc);
    to_src.record(cmd);
    const VkBufferImageCopy region = slabs.region(z0, z1);
    vkCmdCopyImageToBuffer(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(), 1, &region);
    BarrierBatch after;
    if (z1 == slabs.slices) after.transition(image, final_use);
    after.buffer_to_host(readback.get());
    after.record(cmd);
    VKVOL_TRY(commands.submit_and_wait());
    VKVOL_TRY(readback.invalidate(ctx));
    read(z0, z1, {static_cast<const std::byte*>(readback.mapped()), slabs.slice_bytes * std::size_t(z1 - z0)});
  }
  return {};
}

Result<Buffer> download_image(Context& ctx, Commands& commands, Image& image, ImageUse final_use) {
  const VkExtent3D e = image.extent();
  const VkDeviceSize bytes = VkDeviceSize(e.width) * e.height * e.depth * image.layers() * texel_bytes(image.format());
  VKVOL_ASSIGN(Buffer readback, Buffer::create(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, BufferKind::Readback,
                                               "image readback"));
  VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
  BarrierBatch to_src;
  to_src.transition(image, ImageUse::TransferSrc);
  to_src.record(cmd);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, image.layers()};
  region.imageExtent = e;
  vkCmdCopyImageToBuffer(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(), 1, &region);
  BarrierBatch after;
  after.transition(image, final_use);
  after.buffer_to_host(readback.get());
  after.record(cmd);
  VKVOL_TRY(commands.submit_and_wait());
  VKVOL_TRY(readback.invalidate(ctx));
  return readback;
}

}  // namespace vkvol::vk
