// Descriptor sets: a layout with the pool sized for exactly its sets, and a writer that collects
// the bindings of one set and updates them in one call.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <span>
#include <vector>

#include "vk/context.h"
#include "vk/unique.h"

namespace vkvol::vk {

struct DescriptorSets {
  Unique<VkDescriptorSetLayout> layout;
  Unique<VkDescriptorPool> pool;
  std::vector<VkDescriptorSet> sets;  // freed with the pool
};

// `count` sets of one layout.
Result<DescriptorSets> create_descriptor_sets(Context& ctx, std::span<const VkDescriptorSetLayoutBinding> bindings,
                                              std::uint32_t count = 1);

class DescriptorWriter {
 public:
  DescriptorWriter& sampled_image(std::uint32_t binding, VkSampler sampler, VkImageView view);
  DescriptorWriter& storage_image(std::uint32_t binding, VkImageView view);
  DescriptorWriter& uniform_buffer(std::uint32_t binding, VkBuffer buffer, VkDeviceSize size);
  void update(VkDevice device, VkDescriptorSet set);

 private:
  static constexpr std::size_t kMax = 8;
  std::array<VkDescriptorImageInfo, kMax> images_{};  // fixed storage: writes point into it
  std::array<VkDescriptorBufferInfo, kMax> buffers_{};
  std::array<VkWriteDescriptorSet, kMax> writes_{};
  std::size_t image_count_ = 0, buffer_count_ = 0, write_count_ = 0;
};

}  // namespace vkvol::vk
