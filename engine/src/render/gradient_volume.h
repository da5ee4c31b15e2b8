// The gradient of the volume's data values, computed once per volume on the GPU (compute
// shader), for the surface shading of translucency. Built only when a transfer function has
// surface weight: otherwise nothing is allocated.
#pragma once

#include "render/volume_texture.h"
#include "vk/commands.h"
#include "vk/image.h"
#include "vk/unique.h"

namespace vkvol::render {

class GradientVolume {
 public:
  // Reads the volume (SampledCompute) and writes the gradient image (StorageCompute); leaves
  // the gradient in SampledFragment use and the volume in SampledFragment. Waits for completion.
  static Result<GradientVolume> compute(vk::Context& ctx, vk::Commands& commands, VolumeTexture& volume);
  vk::Image& image() { return image_; }

 private:
  vk::Image image_;
};

}  // namespace vkvol::render
