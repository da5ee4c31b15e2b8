// The texel formats a frame's resources use, named once with their size, so the plan's memory
// account is exact; render/formats.h maps each to its VkFormat.
#pragma once

#include <cstdint>

#include "vkvol/render_settings.h"
#include "vkvol/volume_view.h"

namespace vkvol::plan {

enum class TexelFormat {
  R8Unorm, R16Unorm, R16Float, R32Float,         // volumes, single-channel light buffers
  Rgba8Unorm, Rgba16Float, Rgba32Float,          // eye buffers, tables, translucency light buffers
  S8Uint, D24UnormS8Uint, D32FloatS8Uint,        // the termination mask
  Rgb32Float,                                    // slice vertices
};

// "R16G16B16A16_SFLOAT": the Vulkan name without its VK_FORMAT_ prefix.
const char* format_name(TexelFormat format);
std::uint32_t texel_bytes(TexelFormat format);

// The volume keeps the precision it was stored in: 8/16-bit integers as 8/16-bit unorm (signed
// ones offset by 128 or 32768), half as half, other floats and 32-bit integers as 32-bit float
// (narrowing is not exact, and on lavapipe unorm fetches are slower than float ones:
// docs/PERFORMANCE.md). vkvol/volume_view.h states the rule for users.
TexelFormat volume_format(ElementType type);
TexelFormat eye_format(Precision precision);
TexelFormat light_format(Precision precision);              // half-angle: attenuation, one channel
TexelFormat translucent_light_format(Precision precision);  // translucency: (indirect rgb, direct)

}  // namespace vkvol::plan
