#include "vk/descriptors.h"

#include <cassert>
#include <map>

#include "vk/check.h"
#include "vk/pipeline.h"

namespace vkvol::vk {

Result<DescriptorSets> create_descriptor_sets(Context& ctx, std::span<const VkDescriptorSetLayoutBinding> bindings,
                                              std::uint32_t count) {
  DescriptorSets d;
  VKVOL_ASSIGN(d.layout, create_descriptor_set_layout(ctx, bindings));
  std::map<VkDescriptorType, std::uint32_t> per_type;
  for (const auto& b : bindings) per_type[b.descriptorType] += b.descriptorCount * count;
  std::vector<VkDescriptorPoolSize> sizes;
  for (const auto& [type, n] : per_type) sizes.push_back({type, n});
  VKVOL_ASSIGN(d.pool, create_descriptor_pool(ctx, sizes, count));
  for (std::uint32_t i = 0; i < count; ++i) {
    VKVOL_ASSIGN(VkDescriptorSet set, allocate_descriptor_set(ctx, d.pool.get(), d.layout.get()));
    d.sets.push_back(set);
  }
  return d;
}

DescriptorWriter& DescriptorWriter::sampled_image(std::uint32_t binding, VkSampler sampler, VkImageView view) {
  assert(image_count_ < kMax && write_count_ < kMax);
  images_[image_count_] = {sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet& w = writes_[write_count_++];
  w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w.pImageInfo = &images_[image_count_++];
  return *this;
}

DescriptorWriter& DescriptorWriter::storage_image(std::uint32_t binding, VkImageView view) {
  assert(image_count_ < kMax && write_count_ < kMax);
  images_[image_count_] = {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL};
  VkWriteDescriptorSet& w = writes_[write_count_++];
  w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  w.pImageInfo = &images_[image_count_++];
  return *this;
}

DescriptorWriter& DescriptorWriter::uniform_buffer(std::uint32_t binding, VkBuffer buffer, VkDeviceSize size) {
  assert(buffer_count_ < kMax && write_count_ < kMax);
  buffers_[buffer_count_] = {buffer, 0, size};
  VkWriteDescriptorSet& w = writes_[write_count_++];
  w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  w.pBufferInfo = &buffers_[buffer_count_++];
  return *this;
}

void DescriptorWriter::update(VkDevice device, VkDescriptorSet set) {
  for (std::size_t i = 0; i < write_count_; ++i) writes_[i].dstSet = set;
  vkUpdateDescriptorSets(device, static_cast<std::uint32_t>(write_count_), writes_.data(), 0, nullptr);
}

}  // namespace vkvol::vk
