#include "vk/pipeline.h"

#include "vk/check.h"

namespace vkvol::vk {

Result<Unique<VkShaderModule>> create_shader_module(Context& ctx, std::span<const std::uint32_t> spirv) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VkShaderModule m = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateShaderModule(ctx.device(), &info, nullptr, &m));
  return Unique<VkShaderModule>(ctx.device(), m, vkDestroyShaderModule);
}

Result<Unique<VkDescriptorSetLayout>> create_descriptor_set_layout(
    Context& ctx, std::span<const VkDescriptorSetLayoutBinding> bindings) {
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = static_cast<std::uint32_t>(bindings.size());
  info.pBindings = bindings.data();
  VkDescriptorSetLayout l = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &info, nullptr, &l));
  return Unique<VkDescriptorSetLayout>(ctx.device(), l, vkDestroyDescriptorSetLayout);
}

Result<Unique<VkPipelineLayout>> create_pipeline_layout(Context& ctx, std::span<const VkDescriptorSetLayout> sets,
                                                        std::span<const VkPushConstantRange> push_constants) {
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = static_cast<std::uint32_t>(sets.size());
  info.pSetLayouts = sets.data();
  info.pushConstantRangeCount = static_cast<std::uint32_t>(push_constants.size());
  info.pPushConstantRanges = push_constants.data();
  VkPipelineLayout l = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &l));
  return Unique<VkPipelineLayout>(ctx.device(), l, vkDestroyPipelineLayout);
}

namespace {
enum class StencilMode { None, DrawWhereZero, MarkOne };
struct GraphicsPipelineDesc {
  const SlicePipelineDesc& slice;
  bool vertex_input = true;
  bool blending = true;
  StencilMode stencil = StencilMode::None;
  bool color = true;  // one colour attachment of slice.color_format
};
Result<Unique<VkPipeline>> create_graphics_pipeline(Context& ctx, const GraphicsPipelineDesc& g);
}  // namespace

Result<Unique<VkPipeline>> create_slice_pipeline(Context& ctx, const SlicePipelineDesc& desc) {
  return create_graphics_pipeline(
      ctx, {desc, true, true, desc.stencil_format != VK_FORMAT_UNDEFINED ? StencilMode::DrawWhereZero : StencilMode::None});
}

Result<Unique<VkPipeline>> create_saturation_pipeline(Context& ctx, std::span<const std::uint32_t> vertex_spirv,
                                                      std::span<const std::uint32_t> fragment_spirv,
                                                      VkPipelineLayout layout, VkFormat stencil_format) {
  SlicePipelineDesc desc;
  desc.vertex_spirv = vertex_spirv;
  desc.fragment_spirv = fragment_spirv;
  desc.layout = layout;
  desc.stencil_format = stencil_format;
  return create_graphics_pipeline(ctx, {desc, false, false, StencilMode::MarkOne, false});
}

Result<Unique<VkPipeline>> create_fullscreen_pipeline(Context& ctx, std::span<const std::uint32_t> vertex_spirv,
                                                      std::span<const std::uint32_t> fragment_spirv,
                                                      VkPipelineLayout layout, VkFormat color_format,
                                                      const VkSpecializationInfo* fragment_specialization) {
  SlicePipelineDesc desc;
  desc.vertex_spirv = vertex_spirv;
  desc.fragment_spirv = fragment_spirv;
  desc.layout = layout;
  desc.color_format = color_format;
  desc.fragment_specialization = fragment_specialization;
  return create_graphics_pipeline(ctx, {desc, false, false});
}

Result<Unique<VkPipeline>> create_compute_pipeline(Context& ctx, std::span<const std::uint32_t> spirv,
                                                   VkPipelineLayout layout) {
  VKVOL_ASSIGN(auto module, create_shader_module(ctx, spirv));
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                module.get(), "main", nullptr};
  info.layout = layout;
  VkPipeline p = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &p));
  return Unique<VkPipeline>(ctx.device(), p, vkDestroyPipeline);
}

namespace {
Result<Unique<VkPipeline>> create_graphics_pipeline(Context& ctx, const GraphicsPipelineDesc& g) {
  const SlicePipelineDesc& desc = g.slice;
  VKVOL_ASSIGN(auto vert, create_shader_module(ctx, desc.vertex_spirv));
  VKVOL_ASSIGN(auto frag, create_shader_module(ctx, desc.fragment_spirv));

  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vert.get(), "main",
       desc.vertex_specialization},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, frag.get(),
       "main", desc.fragment_specialization}};

  VkVertexInputBindingDescription binding{0, desc.vertex_stride, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attribute{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0};
  VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  if (g.vertex_input) {
    vertex_input.vertexBindingDescriptionCount = 1;
    vertex_input.pVertexBindingDescriptions = &binding;
    vertex_input.vertexAttributeDescriptionCount = 1;
    vertex_input.pVertexAttributeDescriptions = &attribute;
  }

  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;

  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = VK_CULL_MODE_NONE;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;

  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;

  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  if (g.stencil != StencilMode::None) {
    // Both faces: slices are drawn without culling, either winding. Bit 0 = "saturated".
    VkStencilOpState op{};
    op.failOp = op.depthFailOp = VK_STENCIL_OP_KEEP;
    op.compareMask = 1;
    if (g.stencil == StencilMode::DrawWhereZero) {
      op.passOp = VK_STENCIL_OP_KEEP;
      op.compareOp = VK_COMPARE_OP_EQUAL;
      op.writeMask = 0;
      op.reference = 0;
    } else {
      op.passOp = VK_STENCIL_OP_REPLACE;
      op.compareOp = VK_COMPARE_OP_ALWAYS;
      op.writeMask = 1;
      op.reference = 1;
    }
    depth.stencilTestEnable = VK_TRUE;
    depth.front = depth.back = op;
  }

  VkPipelineColorBlendAttachmentState blend{};
  blend.blendEnable = g.blending ? VK_TRUE : VK_FALSE;
  switch (desc.blend) {
    case Blend::Over:
      blend.srcColorBlendFactor = blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      blend.dstColorBlendFactor = blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      break;
    case Blend::Under:
      blend.srcColorBlendFactor = blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_DST_ALPHA;
      blend.dstColorBlendFactor = blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      break;
    case Blend::AccumulateOpacity:
      blend.srcColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_DST_COLOR;
      blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_DST_ALPHA;
      blend.dstColorBlendFactor = blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      break;
  }
  blend.colorBlendOp = blend.alphaBlendOp = VK_BLEND_OP_ADD;
  blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                         VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blend_state{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend_state.attachmentCount = g.color ? 1 : 0;
  blend_state.pAttachments = g.color ? &blend : nullptr;

  const VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = g.color ? 1 : 0;
  rendering.pColorAttachmentFormats = g.color ? &desc.color_format : nullptr;
  rendering.stencilAttachmentFormat = g.stencil != StencilMode::None ? desc.stencil_format : VK_FORMAT_UNDEFINED;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend_state;
  info.pDynamicState = &dynamic;
  info.layout = desc.layout;
  VkPipeline p = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &p));
  return Unique<VkPipeline>(ctx.device(), p, vkDestroyPipeline);
}
}  // namespace

Result<Unique<VkDescriptorPool>> create_descriptor_pool(Context& ctx, std::span<const VkDescriptorPoolSize> sizes,
                                                        std::uint32_t max_sets) {
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.maxSets = max_sets;
  info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  info.pPoolSizes = sizes.data();
  VkDescriptorPool p = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateDescriptorPool(ctx.device(), &info, nullptr, &p));
  return Unique<VkDescriptorPool>(ctx.device(), p, vkDestroyDescriptorPool);
}

Result<VkDescriptorSet> allocate_descriptor_set(Context& ctx, VkDescriptorPool pool, VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  info.descriptorPool = pool;
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &info, &set));
  return set;
}

}  // namespace vkvol::vk
