#include "vk/memory.h"

#include <string>
#include <utility>

#include "vk/check.h"

namespace vkvol::vk {

Result<Memory> Memory::allocate(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags flags,
                                const char* what) {
  const int type = ctx.find_memory_type(req.memoryTypeBits, flags);
  if (type < 0) return make_error(ErrorCode::Unsupported, std::string("no suitable memory type for ") + what);
  const auto& heap = ctx.memory_properties().memoryHeaps[ctx.memory_properties().memoryTypes[type].heapIndex];
  if (req.size > heap.size)
    return make_error(ErrorCode::DeviceLimit, std::string(what) + " needs " + std::to_string(req.size) +
                                                  " bytes but the memory heap holds " + std::to_string(heap.size));
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = req.size;
  info.memoryTypeIndex = static_cast<std::uint32_t>(type);
  VkDeviceMemory handle = VK_NULL_HANDLE;
  const VkResult r = vkAllocateMemory(ctx.device(), &info, nullptr, &handle);
  if (r != VK_SUCCESS) {
    Error e = vulkan_error(r, "vkAllocateMemory");
    e.message = std::string(what) + ": allocating " + std::to_string(req.size) + " bytes: " + e.message;
    return e;
  }
  Memory m;
  m.ctx_ = &ctx;
  m.memory_ = Unique<VkDeviceMemory>(ctx.device(), handle, vkFreeMemory);
  m.size_ = req.size;
  ctx.track_allocation(static_cast<std::int64_t>(req.size));
  if (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
    VKVOL_VK_CHECK(vkMapMemory(ctx.device(), handle, 0, VK_WHOLE_SIZE, 0, &m.mapped_));
  return m;
}

Memory::Memory(Memory&& o) noexcept { *this = std::move(o); }

Memory& Memory::operator=(Memory&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = std::exchange(o.ctx_, nullptr);
    memory_ = std::move(o.memory_);
    size_ = std::exchange(o.size_, 0);
    mapped_ = std::exchange(o.mapped_, nullptr);
  }
  return *this;
}

Memory::~Memory() { release(); }

void Memory::release() {
  if (memory_) {
    ctx_->track_allocation(-static_cast<std::int64_t>(size_));
    memory_.reset();  // freeing implicitly unmaps
  }
  mapped_ = nullptr;
  size_ = 0;
}

}  // namespace vkvol::vk
