// A dynamic-rendering scope over the whole of one colour image: the unit every slice pass is
// recorded in (Granite-style "step, barrier, step").
#pragma once

#include "vk/image.h"

namespace vkvol::render {

// Begins rendering into `image` (which must be in ColorAttachment use) with viewport and
// scissor covering it; `load` CLEAR clears to `clear`. A `stencil` (in StencilAttachment use,
// early ray termination's mask) is attached too, loaded or cleared to 0 alike.
void begin_scope(VkCommandBuffer cmd, const vk::Image& image, VkAttachmentLoadOp load,
                 VkClearColorValue clear = {{0.0f, 0.0f, 0.0f, 0.0f}}, const vk::Image* stencil = nullptr);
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
