// The eye buffer: the colour attachment the slices composite into, and its readback to an Image.
#pragma once

#include "vk/buffer.h"
#include "vk/image.h"
#include "vkvol/image.h"
#include "vkvol/render_settings.h"

namespace vkvol::render {

VkFormat eye_format(Precision precision);

// Converts tightly packed RGBA texels (8-bit unorm, 16F or 32F) to a float Image.
Image texels_to_image(const void* texels, VkFormat format, int width, int height);

class EyeTarget {
 public:
  // (Re)creates the attachment and readback buffer when size or format change.
  Result<void> ensure(vk::Context& ctx, int width, int height, VkFormat format);
  vk::Image& image() { return image_; }

  // Copies the attachment to the readback buffer. Enters: ColorAttachment; leaves: TransferSrc.
  void record_readback(VkCommandBuffer cmd);
  // After the submission finished: converts the texels to linear float RGBA and composites them
  // over `background` (straight RGBA) in float: out = C + (1 − A)·bg·bg.a. Fails if any value is
  // not finite (a NaN must never reach an output).
  Result<Image> read(vk::Context& ctx, glm::dvec4 background) const;

 private:
  vk::Image image_;
  vk::Buffer readback_;
  int width_ = 0, height_ = 0;
};

}  // namespace vkvol::render
