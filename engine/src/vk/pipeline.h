// Shader modules, layouts and the graphics pipeline every slice technique uses: triangles of
// world-space slice polygons, no depth, no culling, fixed-function blending, dynamic rendering.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <vector>

#include "vk/context.h"
#include "vk/unique.h"

namespace vkvol::vk {

Result<Unique<VkShaderModule>> create_shader_module(Context& ctx, std::span<const std::uint32_t> spirv);

Result<Unique<VkDescriptorSetLayout>> create_descriptor_set_layout(
    Context& ctx, std::span<const VkDescriptorSetLayoutBinding> bindings);
Result<Unique<VkPipelineLayout>> create_pipeline_layout(Context& ctx, std::span<const VkDescriptorSetLayout> sets,
                                                        std::span<const VkPushConstantRange> push_constants);

enum class Blend {
  Over,   // premultiplied back-to-front: dst = src + (1 − αsrc)·dst
  Under,  // premultiplied front-to-back: dst = (1 − αdst)·src + dst
  AccumulateOpacity,  // per channel: dst = dst + (1 − dst)·src (light buffers: 1 − transmittance)
};

struct SlicePipelineDesc {
  std::span<const std::uint32_t> vertex_spirv;
  std::span<const std::uint32_t> fragment_spirv;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkFormat color_format = VK_FORMAT_R16G16B16A16_SFLOAT;
  Blend blend = Blend::Over;
  std::uint32_t vertex_stride = 12;  // one vec3 world position per vertex
  const VkSpecializationInfo* vertex_specialization = nullptr;
  const VkSpecializationInfo* fragment_specialization = nullptr;
  // Early ray termination: with a stencil format, fragments draw only where the stencil is 0 (not
  // yet saturated). The test reads the stencil and never writes it; slice shaders neither discard
  // nor write depth, so it runs as an early fragment test and rejected fragments are not shaded.
  VkFormat stencil_format = VK_FORMAT_UNDEFINED;
};

Result<Unique<VkPipeline>> create_slice_pipeline(Context& ctx, const SlicePipelineDesc& desc);

// The saturation pass of early ray termination: a full-viewport triangle with no colour
// attachment whose fragments that survive the shader (it discards unsaturated pixels) write 1 to
// the stencil.
Result<Unique<VkPipeline>> create_saturation_pipeline(Context& ctx, std::span<const std::uint32_t> vertex_spirv,
                                                      std::span<const std::uint32_t> fragment_spirv,
                                                      VkPipelineLayout layout, VkFormat stencil_format);

// The light pass of translucency: a full-viewport triangle (no vertex input) written without
// blending, each fragment computing its texel's new value explicitly.
Result<Unique<VkPipeline>> create_fullscreen_pipeline(Context& ctx, std::span<const std::uint32_t> vertex_spirv,
                                                      std::span<const std::uint32_t> fragment_spirv,
                                                      VkPipelineLayout layout, VkFormat color_format,
                                                      const VkSpecializationInfo* fragment_specialization = nullptr);

Result<Unique<VkPipeline>> create_compute_pipeline(Context& ctx, std::span<const std::uint32_t> spirv,
                                                   VkPipelineLayout layout);

// A pool sized for exactly the sets it will hold.
Result<Unique<VkDescriptorPool>> create_descriptor_pool(Context& ctx, std::span<const VkDescriptorPoolSize> sizes,
                                                        std::uint32_t max_sets);
Result<VkDescriptorSet> allocate_descriptor_set(Context& ctx, VkDescriptorPool pool, VkDescriptorSetLayout layout);

}  // namespace vkvol::vk
