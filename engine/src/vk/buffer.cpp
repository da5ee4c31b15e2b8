#include "vk/buffer.h"

#include <algorithm>
#include <cstring>

#include "vk/check.h"

namespace vkvol::vk {

Result<Buffer> Buffer::create(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferKind kind,
                              const char* what) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer handle = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateBuffer(ctx.device(), &info, nullptr, &handle));
  Buffer b;
  b.buffer_ = Unique<VkBuffer>(ctx.device(), handle, vkDestroyBuffer);
  b.size_ = size;

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), handle, &req);
  constexpr VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
  constexpr VkMemoryPropertyFlags coherent = VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  if (kind == BufferKind::Device) {
    VKVOL_ASSIGN(b.memory_, Memory::allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, what));
  } else if (kind == BufferKind::Readback &&
             ctx.find_memory_type(req.memoryTypeBits, host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT) >= 0) {
    const bool is_coherent =
        ctx.find_memory_type(req.memoryTypeBits, host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT | coherent) >= 0;
    const VkMemoryPropertyFlags flags = host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT | (is_coherent ? coherent : 0);
    VKVOL_ASSIGN(b.memory_, Memory::allocate(ctx, req, flags, what));
    b.coherent_ = is_coherent;
  } else {
    VKVOL_ASSIGN(b.memory_, Memory::allocate(ctx, req, host | coherent, what));
  }
  VKVOL_VK_CHECK(vkBindBufferMemory(ctx.device(), handle, b.memory_.get(), 0));
  return b;
}

Result<void> Buffer::write_dynamic(Context& ctx, Buffer& buffer, const void* data, VkDeviceSize bytes,
                                   VkBufferUsageFlags usage, const char* what) {
  const VkDeviceSize needed = std::max<VkDeviceSize>(bytes, 64);
  if (!buffer.get() || buffer.size() < needed) {
    VKVOL_ASSIGN(buffer, create(ctx, needed + needed / 2, usage, BufferKind::Dynamic, what));
  }
  if (bytes > 0) std::memcpy(buffer.mapped(), data, bytes);
  return buffer.flush(ctx);
}

Result<void> Buffer::flush(Context& ctx) const {
  if (coherent_) return {};
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_.get(), 0, VK_WHOLE_SIZE};
  VKVOL_VK_CHECK(vkFlushMappedMemoryRanges(ctx.device(), 1, &range));
  return {};
}

Result<void> Buffer::invalidate(Context& ctx) const {
  if (coherent_) return {};
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_.get(), 0, VK_WHOLE_SIZE};
  VKVOL_VK_CHECK(vkInvalidateMappedMemoryRanges(ctx.device(), 1, &range));
  return {};
}

}  // namespace vkvol::vk
