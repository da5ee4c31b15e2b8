#include "render/gradient_volume.h"

#include "vk/check.h"
#include "vk/pipeline.h"
#include "vkvol_shaders.h"

namespace vkvol::render {

Result<GradientVolume> GradientVolume::compute(vk::Context& ctx, vk::Commands& commands, VolumeTexture& volume) {
  GradientVolume g;
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_3D;
  // RGBA32F: storage of it is required of every device (rgba16f storage is not), and gradients of
  // 16-bit data keep their full range for the surface-weight thresholds.
  desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  desc.extent = volume.image().extent();
  desc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  desc.what = "gradient volume";
  VKVOL_ASSIGN(g.image_, vk::Image::create(ctx, desc));

  VKVOL_ASSIGN(auto sampler, vk::create_linear_clamp_sampler(ctx));
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VKVOL_ASSIGN(auto set_layout, vk::create_descriptor_set_layout(ctx, bindings));
  const VkDescriptorSetLayout set_layout_handle = set_layout.get();
  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, 32};
  VKVOL_ASSIGN(auto layout, vk::create_pipeline_layout(ctx, {&set_layout_handle, 1}, {&push, 1}));
  VKVOL_ASSIGN(auto pipeline, vk::create_compute_pipeline(ctx, shaders::gradient_comp(), layout.get()));
  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1},
                                        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1}};
  VKVOL_ASSIGN(auto pool, vk::create_descriptor_pool(ctx, sizes, 1));
  VKVOL_ASSIGN(VkDescriptorSet set, vk::allocate_descriptor_set(ctx, pool.get(), set_layout_handle));

  const VkDescriptorImageInfo volume_info{sampler.get(), volume.image().view(),
                                          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  const VkDescriptorImageInfo gradient_info{VK_NULL_HANDLE, g.image_.view(), VK_IMAGE_LAYOUT_GENERAL};
  VkWriteDescriptorSet writes[2] = {};
  for (int i = 0; i < 2; ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = std::uint32_t(i);
    writes[i].descriptorCount = 1;
  }
  writes[0].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  writes[0].pImageInfo = &volume_info;
  writes[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  writes[1].pImageInfo = &gradient_info;
  vkUpdateDescriptorSets(ctx.device(), 2, writes, 0, nullptr);

  struct {
    glm::vec4 inv_spacing, value_map;
  } constants{glm::vec4(glm::vec3(volume.inverse_spacing()), 0.0f),
              glm::vec4(float(volume.sample_scale()), float(volume.sample_bias()), 0.0f, 0.0f)};

  VKVOL_ASSIGN(VkCommandBuffer cmd, commands.begin());
  vk::BarrierBatch before;
  g.image_.set_use(vk::ImageUse::Undefined);
  before.transition(volume.image(), vk::ImageUse::SampledCompute);
  before.transition(g.image_, vk::ImageUse::StorageCompute);
  before.record(cmd);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.get(), 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cmd, layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
  const VkExtent3D e = desc.extent;
  vkCmdDispatch(cmd, (e.width + 3) / 4, (e.height + 3) / 4, (e.depth + 3) / 4);
  vk::BarrierBatch after;
  after.transition(g.image_, vk::ImageUse::SampledFragment);
  after.transition(volume.image(), vk::ImageUse::SampledFragment);
  after.record(cmd);
  VKVOL_TRY(commands.submit_and_wait());
  return g;
}

}  // namespace vkvol::render
