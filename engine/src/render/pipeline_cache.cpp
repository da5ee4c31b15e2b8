#include "render/pipeline_cache.h"

#include <cstring>

namespace vkvol::render {
namespace {

// The key: every value that shapes the pipeline, as bytes. Shaders are named by their SPIR-V's
// address and size (embedded arrays: one per shader for the process's life).
class Key {
 public:
  template <class T>
  Key& add(const T& value) {
    key_.append(reinterpret_cast<const char*>(&value), sizeof(T));
    return *this;
  }
  Key& add(std::span<const std::uint32_t> spirv) { return add(spirv.data()).add(spirv.size()); }
  Key& add(const VkSpecializationInfo* info) {
    if (!info) return add(0);
    add(info->mapEntryCount);
    for (std::uint32_t i = 0; i < info->mapEntryCount; ++i) add(info->pMapEntries[i]);
    key_.append(static_cast<const char*>(info->pData), info->dataSize);
    return *this;
  }
  std::string take() { return std::move(key_); }

 private:
  std::string key_;
};

}  // namespace

Result<VkPipeline> PipelineCache::slice(vk::Context& ctx, const vk::SlicePipelineDesc& d) {
  std::string key = Key()
                        .add('s')
                        .add(d.vertex_spirv)
                        .add(d.fragment_spirv)
                        .add(d.layout)
                        .add(d.color_format)
                        .add(d.blend)
                        .add(d.vertex_stride)
                        .add(d.vertex_specialization)
                        .add(d.fragment_specialization)
                        .add(d.stencil_format)
                        .take();
  if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second.get();
  VKVOL_ASSIGN(auto pipeline, vk::create_slice_pipeline(ctx, d));
  const VkPipeline handle = pipeline.get();
  pipelines_.emplace(std::move(key), std::move(pipeline));
  return handle;
}

Result<VkPipeline> PipelineCache::fullscreen(vk::Context& ctx, std::span<const std::uint32_t> vertex_spirv,
                                             std::span<const std::uint32_t> fragment_spirv, VkPipelineLayout layout,
                                             VkFormat color_format, const VkSpecializationInfo* fragment_specialization) {
  std::string key = Key()
                        .add('f')
                        .add(vertex_spirv)
                        .add(fragment_spirv)
                        .add(layout)
                        .add(color_format)
                        .add(fragment_specialization)
                        .take();
  if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second.get();
  VKVOL_ASSIGN(auto pipeline, vk::create_fullscreen_pipeline(ctx, vertex_spirv, fragment_spirv, layout, color_format,
                                                             fragment_specialization));
  const VkPipeline handle = pipeline.get();
  pipelines_.emplace(std::move(key), std::move(pipeline));
  return handle;
}

}  // namespace vkvol::render
