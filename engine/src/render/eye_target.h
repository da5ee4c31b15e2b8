// The eye buffer: the colour attachment the slices composite into, and its readback to an Image;
// for early ray termination also its mask (a stencil of the same size, 1 where the pixel's alpha
// reached the threshold) and the saturation pass that sets it.
#pragma once

#include "vk/buffer.h"
#include "vk/descriptors.h"
#include "vk/image.h"
#include "vk/unique.h"
#include "vkvol/image.h"
#include "vkvol/render_settings.h"

namespace vkvol::render {

VkFormat eye_format(Precision precision);

// Converts tightly packed RGBA texels (8-bit unorm, 16F or 32F) to a float Image.
Image texels_to_image(const void* texels, VkFormat format, int width, int height);

// The first stencil format the device can attach (S8_UINT, then the combined depth-stencil ones
// one of which every device supports); VK_FORMAT_UNDEFINED if none.
VkFormat termination_mask_format(vk::Context& ctx);

class EyeTarget {
 public:
  // (Re)creates the attachment and readback buffer when size or format change.
  Result<void> ensure(vk::Context& ctx, int width, int height, VkFormat format);
  vk::Image& image() { return image_; }
  VkExtent3D extent() const { return image_.extent(); }

  // Copies the attachment to the readback buffer. Enters: ColorAttachment; leaves: TransferSrc.
  void record_readback(VkCommandBuffer cmd);
  // After the submission finished: converts the texels to linear float RGBA and composites them
  // over `background` (straight RGBA) in float: out = C + (1 − A)·bg·bg.a. Fails if any value is
  // not finite (a NaN must never reach an output).
  // With `supersample` n > 1 each output pixel is the mean of an n×n block (the target is n times
  // the output's size).
  Result<Image> read(vk::Context& ctx, glm::dvec4 background, int supersample = 1) const;
  // The same into the caller's memory (valid, of the output's size), in its format; on an error
  // nothing is written.
  Result<void> read(vk::Context& ctx, glm::dvec4 background, const PixelBuffer& out, int supersample = 1) const;

  // Creates the termination mask and the saturation pass (once per eye buffer). Fails with
  // Unsupported when the device has no stencil format.
  Result<void> ensure_termination_mask(vk::Context& ctx);
  vk::Image& termination_mask() { return mask_; }
  // Saturation pass: sets the mask where the eye buffer's alpha ≥ `threshold`, within `rect`.
  // Enters: eye buffer ColorAttachment, mask StencilAttachment; leaves: eye buffer
  // SampledFragment, mask StencilAttachment.
  void record_saturation(VkCommandBuffer cmd, float threshold, VkRect2D rect);

 private:
  // Row y of the readback as premultiplied float RGBA over `bg` (premultiplied).
  void composited_row(int y, glm::vec4 bg, float* out) const;

  vk::Image image_;
  vk::Buffer readback_;
  int width_ = 0, height_ = 0;
  // Early ray termination (made on first use; the descriptor samples image_).
  vk::Image mask_;
  vk::Unique<VkSampler> sampler_;
  vk::DescriptorSets saturation_set_;
  vk::Unique<VkPipelineLayout> saturation_layout_;
  vk::Unique<VkPipeline> saturation_pipeline_;
  VkFormat saturation_format_ = VK_FORMAT_UNDEFINED;
};

}  // namespace vkvol::render
