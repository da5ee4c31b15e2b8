#include "render/gradient_volume.h"

#include "vk/check.h"
#include "vk/descriptors.h"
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
  VKVOL_ASSIGN(auto descriptors, vk::create_descriptor_sets(ctx, bindings));
  const VkDescriptorSetLayout set_layout_handle = descriptors.layout.get();
  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, 32};
  VKVOL_ASSIGN(auto layout, vk::create_pipeline_layout(ctx, {&set_layout_handle, 1}, {&push, 1}));
  VKVOL_ASSIGN(auto pipeline, vk::create_compute_pipeline(ctx, shaders::gradient_comp(), layout.get()));
  const VkDescriptorSet set = descriptors.sets[0];
  vk::DescriptorWriter()
      .sampled_image(0, sampler.get(), volume.image().view())
      .storage_image(1, g.image_.view())
      .update(ctx.device(), set);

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
