// The volume on the GPU: a 3D texture of the source type, and the maps from world space to
// texture coordinates and from sampled texel values back to data values.
#pragma once

#include <glm/glm.hpp>

#include "vk/commands.h"
#include "vk/image.h"
#include "scene/voxel_rows.h"
#include "vkvol/volume.h"

namespace vkvol::render {

class VolumeTexture {
 public:
  // In the format vkvol/volume_view.h states for the view's type (R32_SFLOAT where the device
  // cannot filter that one), encoded slab by slab from the caller's memory. Leaves the image in
  // SampledFragment use.
  static Result<VolumeTexture> upload(vk::Context& ctx, vk::Commands& commands, const VoxelRows& volume);

  vk::Image& image() { return image_; }
  const Box& bounds() const { return bounds_; }
  double value_min() const { return value_min_; }
  double value_max() const { return value_max_; }

  // data value = sampled · sample_scale + sample_bias
  double sample_scale() const { return sample_scale_; }
  double sample_bias() const { return sample_bias_; }
  // texture coordinate = world · scale + offset: voxel i sits at texel centre (i + 0.5)/dims.
  glm::dvec3 world_to_texel_scale() const { return texel_scale_; }
  glm::dvec3 world_to_texel_offset() const { return texel_offset_; }
  glm::dvec3 inverse_spacing() const { return inverse_spacing_; }

 private:
  vk::Image image_;
  Box bounds_;
  double value_min_ = 0.0, value_max_ = 1.0;
  double sample_scale_ = 1.0, sample_bias_ = 0.0;
  glm::dvec3 texel_scale_{1.0}, texel_offset_{0.0};
  glm::dvec3 inverse_spacing_{1.0};
};

}  // namespace vkvol::render
