#include "render/technique_bindings.h"

#include <vector>

namespace vkvol::render {

Result<TechniqueBindings> TechniqueBindings::create(vk::Context& ctx, const Layout& layout) {
  constexpr VkShaderStageFlags frag = VK_SHADER_STAGE_FRAGMENT_BIT;
  std::vector<VkDescriptorSetLayoutBinding> bindings = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | frag, nullptr},
  };
  for (std::uint32_t i = 0; i < layout.extra_textures; ++i)
    bindings.push_back({3 + i, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, frag, nullptr});
  const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | frag, 0, layout.push_constant_bytes};
  const std::span<const VkPushConstantRange> pushes =
      layout.push_constant_bytes > 0 ? std::span(&push, 1) : std::span<const VkPushConstantRange>{};

  TechniqueBindings t;
  VKVOL_ASSIGN(t.sampler, vk::create_linear_clamp_sampler(ctx));
  VKVOL_ASSIGN(t.descriptors, vk::create_descriptor_sets(ctx, bindings, layout.sets));
  const VkDescriptorSetLayout set_layout = t.descriptors.layout.get();
  VKVOL_ASSIGN(t.layout, vk::create_pipeline_layout(ctx, {&set_layout, 1}, pushes));
  VKVOL_ASSIGN(t.params_buffer, vk::Buffer::create(ctx, layout.params_bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                                   vk::BufferKind::Dynamic, layout.params_name));
  return t;
}

Result<void> TechniqueBindings::write_vertices(vk::Context& ctx, std::span<const glm::vec3> v, const char* what) {
  return vk::Buffer::write_dynamic(ctx, vertices, v.data(), v.size() * sizeof(glm::vec3),
                                   VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, what);
}

}  // namespace vkvol::render
