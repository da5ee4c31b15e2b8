// What every slice technique holds besides its pipelines: a linear clamp-to-edge sampler, its
// descriptor sets (one layout), the pipeline layout, and the host-written buffers of a frame (the
// parameter block and the slice vertices).
#pragma once

#include <cstring>
#include <span>

#include <glm/glm.hpp>

#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/image.h"
#include "vk/pipeline.h"

namespace vkvol::render {

struct TechniqueBindings {
  // One descriptor layout serves every slice technique: binding 0 the volume (or its slice
  // stack), 1 the transfer table, 2 the parameter block (vertex and fragment stages), then
  // `extra_textures` more sampled images from binding 3 (light buffers, tables, gradient).
  struct Layout {
    std::uint32_t extra_textures = 0;
    VkDeviceSize params_bytes = 0;
    const char* params_name = "parameters";
    std::uint32_t sets = 1;                 // descriptor sets (translucency: one per light buffer)
    std::uint32_t push_constant_bytes = 0;  // vertex and fragment stages
  };
  static Result<TechniqueBindings> create(vk::Context& ctx, const Layout& layout);

  // Host data for this frame: the previous submission has completed, so overwriting is safe.
  template <class Params>
  Result<void> write_params(vk::Context& ctx, const Params& params) {
    std::memcpy(params_buffer.mapped(), &params, sizeof(Params));
    return params_buffer.flush(ctx);
  }
  Result<void> write_vertices(vk::Context& ctx, std::span<const glm::vec3> vertices, const char* what = "slice vertices");

  VkDescriptorSet set(std::size_t i = 0) const { return descriptors.sets[i]; }

  vk::Unique<VkSampler> sampler;
  vk::DescriptorSets descriptors;
  vk::Unique<VkPipelineLayout> layout;
  vk::Buffer params_buffer;
  vk::Buffer vertices;
};

}  // namespace vkvol::render
