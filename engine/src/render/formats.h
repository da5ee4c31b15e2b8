// The one table from the plan's texel formats to Vulkan's, and images made to a plan's need.
#pragma once

#include <vulkan/vulkan.h>

#include <optional>

#include "plan/frame_plan.h"
#include "vk/image.h"

namespace vkvol::render {

VkFormat vk_format(plan::TexelFormat format);
// The plan's name for a Vulkan format vkvol creates; none for others.
std::optional<plan::TexelFormat> texel_format(VkFormat format);

// Makes `image` the 2D image `need` describes (its format and extent), unless it already is.
Result<void> ensure_image(vk::Context& ctx, const plan::ResourceNeed& need, VkImageUsageFlags usage, vk::Image& image);

}  // namespace vkvol::render
