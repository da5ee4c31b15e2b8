// Translucency (Kniss et al., IEEE Vis 2002): half-angle slicing with a chromatic, blurred
// indirect light term and surface/volume shading mixed by gradient magnitude. Two light buffers
// ping-pong: the light pass for slice i reads `cur` (five taps, for the blur) and writes `next`.
// They hold the attenuation 1 − T, which keeps faint attenuation exact in half floats.
#pragma once

#include <map>
#include <optional>
#include <utility>

#include "render/frame.h"
#include "render/gradient_volume.h"
#include "render/transfer_texture.h"
#include "translucent_params.h"
#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/pipeline.h"

namespace vkvol::render {

// Per-slice variance of the indirect blur, in world units² per axis. Distance rule: Gaussian
// variance grows linearly with distance, σ_blur(D) = D·tan(θ/2) at the reference distance D, so
// one slice adds D·tan²(θ/2)·Δ — independent of how the distance is cut into slices. Per-slice
// rule (Kniss 2002): a fixed disk of radius D·tan(θ/2) every slice, variance r²/4 per axis.
double blur_variance_per_slice(const IndirectLight& indirect, double light_path);

class Translucent {
 public:
  static Result<Translucent> create(vk::Context& ctx);

  // Needs exactly one light. Touches: the eye buffer (enters any use, leaves ColorAttachment),
  // the two light buffers (owned; cur: SampledFragment for both passes, next: ColorAttachment,
  // swapped each slice), volume, tables and gradient (SampledFragment); with early termination the
  // eye target's mask (cleared; StencilAttachment) and the eye buffer SampledFragment in between.
  Result<void> record(Frame& frame, TransferTexture& indirect_table, GradientVolume* gradient);

  // The light buffer after the last light pass (diagnostics and tests): (T_i rgb, T_d).
  Result<Image> read_light_buffer(vk::Context& ctx, vk::Commands& commands);

 private:
  Result<void> ensure_light_buffers(vk::Context& ctx, std::uint32_t width, std::uint32_t height, VkFormat format);
  // mask_format: early termination's stencil (UNDEFINED: none).
  Result<VkPipeline> eye_pipeline(vk::Context& ctx, VkFormat format, vk::Blend blend, bool surface, VkFormat mask_format);
  Result<VkPipeline> light_pipeline(vk::Context& ctx, VkFormat format);

  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets descriptors_;  // sets[k] samples light_[k] as `cur`
  vk::Unique<VkPipelineLayout> layout_;
  std::map<std::tuple<VkFormat, vk::Blend, bool, VkFormat>, vk::Unique<VkPipeline>> eye_pipelines_;
  std::map<VkFormat, vk::Unique<VkPipeline>> light_pipelines_;
  vk::Buffer params_;
  vk::Buffer vertices_;
  vk::Image light_[2];
  int last_written_ = 0;
};

VkFormat translucent_light_format(Precision precision);

// The light buffer texels that can differ from "fully lit": the light's view of `box` grown by
// four standard deviations of the total blur (and two texels). Light passes are scissored to it.
VkRect2D light_region(const glm::dmat4& light_view_proj, const Box& box, std::uint32_t width, std::uint32_t height,
                      double total_variance_texels);

}  // namespace vkvol::render
