// A dynamic-rendering scope over the whole of one colour image: the unit every slice pass is
// recorded in (Granite-style "step, barrier, step").
#pragma once

#include "vk/image.h"

namespace vkvol::render {

// Begins rendering into `image` (which must be in ColorAttachment use) with viewport and
// scissor covering it; `load` CLEAR clears to `clear`.
void begin_scope(VkCommandBuffer cmd, const vk::Image& image, VkAttachmentLoadOp load,
                 VkClearColorValue clear = {{0.0f, 0.0f, 0.0f, 0.0f}});
inline void end_scope(VkCommandBuffer cmd) { vkCmdEndRendering(cmd); }

}  // namespace vkvol::render
