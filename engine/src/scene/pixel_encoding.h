// Pixels as the outputs store them: the one place that turns linear premultiplied float RGBA
// into 8-bit sRGB with straight alpha (the PNG writer and caller buffers alike).
#pragma once

#include <array>
#include <cstdint>

#include "vkvol/image.h"

namespace vkvol {

std::array<std::uint8_t, 4> encode_srgb8(const float* premultiplied_rgba);

// Row y of `out` from `width` premultiplied float pixels. `out` must be valid and wide enough.
void write_pixel_row(const PixelBuffer& out, int y, const float* premultiplied_rgba);

}  // namespace vkvol
