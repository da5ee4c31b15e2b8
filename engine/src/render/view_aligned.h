// View-aligned slicing (Real-Time Volume Graphics ch. 3.5): proxy polygons perpendicular to the
// view axis sample the 3D texture and are composited back to front with premultiplied "over" —
// or, with early ray termination, front to back with "under" in chunks of slices, saturated
// pixels stencilled out between chunks.
#pragma once

#include <glm/glm.hpp>

#include <map>
#include <span>

#include "render/frame.h"
#include "slice_params.h"
#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/pipeline.h"

namespace vkvol::render {

class ViewAligned {
 public:
  static Result<ViewAligned> create(vk::Context& ctx);

  // Plans the slices, clears the eye buffer and composites the slices into it. Reads volume and
  // table (SampledFragment). Enters: eye buffer in any use; leaves: ColorAttachment. With early
  // termination also the eye target's mask (cleared; StencilAttachment).
  Result<void> record(Frame& frame);

 private:
  // Without a mask format: back to front ("over"); with one: front to back ("under"), stencil tested.
  Result<VkPipeline> pipeline_for(vk::Context& ctx, VkFormat format, VkFormat mask_format);

  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets descriptors_;
  vk::Unique<VkPipelineLayout> layout_;
  std::map<std::pair<VkFormat, VkFormat>, vk::Unique<VkPipeline>> pipelines_;
  vk::Buffer params_;
  vk::Buffer vertices_;
};

}  // namespace vkvol::render
