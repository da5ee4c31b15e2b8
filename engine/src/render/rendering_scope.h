// A dynamic-rendering scope over the whole of one colour image: the unit every slice pass is
// recorded in (Granite-style "step, barrier, step").
#pragma once

#include "slicing/screen_rect.h"
#include "vk/image.h"

namespace vkvol::render {

// Begins rendering into `image` (which must be in ColorAttachment use) with viewport and
// scissor covering it; `load` CLEAR clears to `clear`. A `stencil` (in StencilAttachment use,
// early ray termination's mask) is attached too, loaded or cleared to 0 alike.
void begin_scope(VkCommandBuffer cmd, const vk::Image& image, VkAttachmentLoadOp load,
                 VkClearColorValue clear = {{0.0f, 0.0f, 0.0f, 0.0f}}, const vk::Image* stencil = nullptr);
// Copies `rect` of the 2D image `source` into layer `layer` of the array image `target`, with the
// rectangle's corner at `target_corner` there. Leaves source in TransferSrc use, target in
// TransferDst (a brick's light history or light samples, slice by slice).
void copy_rect_to_layer(VkCommandBuffer cmd, vk::Image& source, const slicing::PixelRect& rect, vk::Image& target,
                        std::uint32_t layer, VkOffset2D target_corner);
// A scope with only a stencil attachment (loaded), for the saturation pass.
void begin_stencil_scope(VkCommandBuffer cmd, const vk::Image& stencil);
inline void end_scope(VkCommandBuffer cmd) { vkCmdEndRendering(cmd); }
// Viewport and scissor covering `extent` (every pipeline here keeps both dynamic).
void set_viewport_and_scissor(VkCommandBuffer cmd, VkExtent3D extent);

// One slice pass: `count` vertices from `first` with one pipeline and descriptor set.
struct SliceDraw {
  VkPipeline pipeline;
  VkPipelineLayout layout;
  VkDescriptorSet set;
  VkBuffer vertices;
  std::uint32_t first, count;
  // Set: only these pixels (a brick's rectangle); fragments elsewhere would be discarded anyway.
  const VkRect2D* scissor = nullptr;
  std::uint32_t first_instance = 0;  // the shaders' gl_InstanceIndex (a half-angle eye pass: its slice)
};
// Binds and draws, inside a scope already begun.
void record_draw(VkCommandBuffer cmd, const SliceDraw& draw);

// A whole scope around one slice pass (loading what `image` and `stencil` hold).
void draw_in_scope(VkCommandBuffer cmd, const vk::Image& image, const SliceDraw& draw,
                   const vk::Image* stencil = nullptr);

}  // namespace vkvol::render
