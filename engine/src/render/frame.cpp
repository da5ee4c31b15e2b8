#include "render/frame.h"

#include <algorithm>
#include <cfloat>

namespace vkvol::render {

glm::vec4 table_map(const Frame& frame) {
  const glm::dvec2 to_table = TransferTexture::value_to_texcoord(frame.table_data);
  return glm::vec4(float(frame.volume.sample_scale() * to_table.x),
                   float(frame.volume.sample_bias() * to_table.x + to_table.y), 0.0f, 0.0f);
}

const VkRect2D* brick_scissor(const plan::FramePlan& plan, const slicing::PixelRect& rect, VkRect2D& storage) {
  if (!plan.brick) return nullptr;
  storage = {{rect.x, rect.y}, {std::uint32_t(std::max(rect.width, 0)), std::uint32_t(std::max(rect.height, 0))}};
  return &storage;
}

Result<gpu::ClipParams> clip_params(const plan::FramePlan& plan) {
  static_assert(VKVOL_MAX_CLIP_HALF_SPACES == 6 + RenderSettings::kMaxClipPlanes);
  gpu::ClipParams clip{};
  if (plan.clips.size() > VKVOL_MAX_CLIP_HALF_SPACES)
    return make_error(ErrorCode::Internal, "more clip half-spaces than the shaders hold");
  for (std::size_t i = 0; i < plan.clips.size(); ++i)
    clip.planes[i] = glm::vec4(glm::vec3(plan.clips[i].normal), float(plan.clips[i].offset));
  if (plan.brick) {
    // Infinite sides become the largest float: a uniform holds no infinity on every driver.
    const auto to_float = [](glm::dvec3 v) {
      return glm::vec4(glm::vec3(glm::clamp(v, -double(FLT_MAX), double(FLT_MAX))), 0.0f);
    };
    clip.brick_min = to_float(plan.brick->min);
    clip.brick_max = to_float(plan.brick->max);
  }
  return clip;
}

FragmentConstants::FragmentConstants(const Frame& frame, const plan::FramePlan& plan, bool own_switch)
    : data_{own_switch ? VK_TRUE : VK_FALSE, std::int32_t(plan.clips.size()), plan.preintegrated ? VK_TRUE : VK_FALSE,
            frame.camera.projection == Projection::Perspective ? VK_TRUE : VK_FALSE,
            is_lit(plan.technique) && !frame.lights.empty() && frame.lights[0].type == LightType::Point ? VK_TRUE
                                                                                                   : VK_FALSE,
            plan.brick ? VK_TRUE : VK_FALSE, plan.light_from_history ? VK_TRUE : VK_FALSE,
            plan.technique == Technique::Translucent && frame.tf && frame.tf->indirect.model == IndirectModel::Physical
                ? VK_TRUE
                : VK_FALSE} {}

VkSpecializationInfo FragmentConstants::info() const {
  return {std::uint32_t(entries_.size()), entries_.data(), sizeof(Data), &data_};
}

Result<void> Frame::slice_done(std::size_t done, std::size_t total) {
  if (!chunked || chunks <= 1 || done == 0 || done >= total) return {};
  // Chunks hold equal shares of the slices: a boundary lies wherever done·chunks/total steps up,
  // so callers that report every few slices still split where one passed.
  const std::size_t before = chunk_mark;
  chunk_mark = done;
  if (done * chunks / total == before * chunks / total) return {};
  VKVOL_ASSIGN(cmd, chunked->next_chunk());
  return {};
}

}  // namespace vkvol::render
