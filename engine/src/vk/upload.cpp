#include "vk/upload.h"

#include <algorithm>
#include <cstring>

#include "vk/buffer.h"

namespace vkvol::vk {

Result<void> upload_image(Context& ctx, Commands& commands, Image& image, std::span<const std::byte> texels,
                          ImageUse final_use) {
  VKVOL_ASSIGN(Buffer staging, Buffer::create(ctx, texels.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                              BufferKind::Staging, "staging buffer"));
  std::memcpy(staging.mapped(), texels.data(), texels.size());
  VKVOL_TRY(staging.flush(ctx));

  VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
  BarrierBatch to_dst;
  image.set_use(ImageUse::Undefined);  // the whole image is overwritten
  to_dst.transition(image, ImageUse::TransferDst);
  to_dst.record(cmd);

  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, image.layers()};
  region.imageExtent = image.extent();
  vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);

  BarrierBatch to_final;
  to_final.transition(image, final_use);
  to_final.record(cmd);
  return commands.submit_and_wait();
}

Result<void> upload_image_slabs(Context& ctx, Commands& commands, Image& image, const SlabFill& fill,
                                ImageUse final_use, std::size_t staging_bytes) {
  const VkExtent3D e = image.extent();
  const std::size_t slice_bytes = std::size_t(e.width) * e.height * texel_bytes(image.format());
  const int depth = int(e.depth);
  const int slab = std::clamp(int(staging_bytes / std::max<std::size_t>(slice_bytes, 1)), 1, depth);
  VKVOL_ASSIGN(Buffer staging, Buffer::create(ctx, slice_bytes * std::size_t(slab), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                              BufferKind::Staging, "staging buffer"));
  image.set_use(ImageUse::Undefined);  // the whole image is overwritten
  for (int z0 = 0; z0 < depth; z0 += slab) {
    const int z1 = std::min(depth, z0 + slab);
    // The previous slab's copy has completed (submit_and_wait), so the buffer is free to refill.
    fill(z0, z1, {static_cast<std::byte*>(staging.mapped()), slice_bytes * std::size_t(z1 - z0)});
    VKVOL_TRY(staging.flush(ctx));
    VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
    BarrierBatch to_dst;
    to_dst.transition(image, ImageUse::TransferDst);
    to_dst.record(cmd);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageOffset = {0, 0, z0};
    region.imageExtent = {e.width, e.height, std::uint32_t(z1 - z0)};
    vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    if (z1 == depth) {
      BarrierBatch to_final;
      to_final.transition(image, final_use);
      to_final.record(cmd);
    }
    VKVOL_TRY(commands.submit_and_wait());
  }
  return {};
}

Result<Buffer> download_image(Context& ctx, Commands& commands, Image& image, ImageUse final_use) {
  const VkExtent3D e = image.extent();
  const VkDeviceSize bytes = VkDeviceSize(e.width) * e.height * e.depth * texel_bytes(image.format());
  VKVOL_ASSIGN(Buffer readback, Buffer::create(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, BufferKind::Readback,
                                               "image readback"));
  VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
  BarrierBatch to_src;
  to_src.transition(image, ImageUse::TransferSrc);
  to_src.record(cmd);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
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
