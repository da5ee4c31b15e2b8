// Host → device uploads through a staging buffer.
#pragma once

#include <cstddef>
#include <span>

#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/image.h"

namespace vkvol::vk {

// Copies tightly packed texels into the whole of `image` (all layers) and leaves it in
// `final_use`. Enters: any use; leaves: final_use. Waits for completion.
Result<void> upload_image(Context& ctx, Commands& commands, Image& image, std::span<const std::byte> texels,
                          ImageUse final_use);

// Copies the whole of `image` (one layer, tightly packed) to a new host-visible buffer and leaves
// the image in `final_use`. Enters: any use. Waits for completion; the buffer is ready to read.
Result<Buffer> download_image(Context& ctx, Commands& commands, Image& image, ImageUse final_use);

}  // namespace vkvol::vk
