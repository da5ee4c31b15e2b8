// The three stacks of 2D slices of axis-aligned slicing: for each axis a, a 2D array image with
// one layer per voxel plane along a. Layer texel (s, t) of stack a is voxel coordinate s along
// axis (a+1) mod 3 and t along (a+2) mod 3, so the z stack has the volume's own memory order.
// Texels keep the volume texture's format: the stacks take three times its memory.
#pragma once

#include <array>
#include <cstdint>

#include "render/volume_texture.h"
#include "vk/commands.h"
#include "vk/image.h"

namespace vkvol::render {

class SliceStacks {
 public:
  // Reads the volume texture back once and transposes it on the host into three uploads; submits
  // through `commands` (not a frame's command buffer) and waits. Volume: enters SampledFragment
  // (or any use), goes through TransferSrc, leaves SampledFragment. Stacks leave SampledFragment.
  static Result<SliceStacks> build(vk::Context& ctx, vk::Commands& commands, VolumeTexture& volume);

  vk::Image& stack(int axis) { return stacks_[static_cast<std::size_t>(axis)]; }
  glm::ivec3 dims() const { return dims_; }
  // Texel bytes of the three stacks: 3 × the volume texture's.
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::array<vk::Image, 3> stacks_;
  glm::ivec3 dims_{0};
  std::uint64_t bytes_ = 0;
};

}  // namespace vkvol::render
