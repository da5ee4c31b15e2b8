// Every graphics pipeline a technique uses, made on first use and kept for the engine's life,
// keyed on the whole description that made it (shaders, layout, formats, blending, specialization
// data), so a second pipeline of the same state is never built and no technique keeps a map.
#pragma once

#include <span>
#include <string>
#include <unordered_map>

#include "vk/pipeline.h"

namespace vkvol::render {

class PipelineCache {
 public:
  Result<VkPipeline> slice(vk::Context& ctx, const vk::SlicePipelineDesc& desc);
  // A full-viewport triangle without blending (translucency's light pass).
  Result<VkPipeline> fullscreen(vk::Context& ctx, std::span<const std::uint32_t> vertex_spirv,
                                std::span<const std::uint32_t> fragment_spirv, VkPipelineLayout layout,
                                VkFormat color_format, const VkSpecializationInfo* fragment_specialization = nullptr);
  std::size_t size() const { return pipelines_.size(); }

 private:
  std::unordered_map<std::string, vk::Unique<VkPipeline>> pipelines_;  // key: the description's bytes
};

}  // namespace vkvol::render
