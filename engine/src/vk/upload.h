// Host → device uploads through a staging buffer.
#pragma once

#include <cstddef>
#include <functional>
#include <span>

#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/image.h"

namespace vkvol::vk {

// Copies tightly packed texels into the whole of `image` (all layers) and leaves it in
// `final_use`. Enters: any use; leaves: final_use. Waits for completion.
Result<void> upload_image(Context& ctx, Commands& commands, Image& image, std::span<const std::byte> texels,
                          ImageUse final_use);

// Fills the whole of `image` a slab of slices (the depth slices of a 3D image, or its layers) at a
// time through one staging buffer of at most about `staging_bytes` (one slice at least), so the
// host holds one slab however large the image: fill(z0, z1, dst) writes slices z0..z1−1, tightly
// packed, into dst. Enters: any use; leaves: final_use. Waits for completion.
using SlabFill = std::function<void(int z0, int z1, std::span<std::byte> dst)>;
Result<void> upload_image_slabs(Context& ctx, Commands& commands, Image& image, const SlabFill& fill,
                                ImageUse final_use, std::size_t staging_bytes = std::size_t(16) << 20);

// Copies the whole of `image` (every layer, tightly packed, layer after layer) to a new host-visible buffer and leaves
// the image in `final_use`. Enters: any use. Waits for completion; the buffer is ready to read.
Result<Buffer> download_image(Context& ctx, Commands& commands, Image& image, ImageUse final_use);
// The same a slab of slices at a time through one readback buffer of at most about
// `readback_bytes` (one slice at least): read(z0, z1, src) gets slices z0..z1−1, tightly packed.
using SlabRead = std::function<void(int z0, int z1, std::span<const std::byte> src)>;
Result<void> download_image_slabs(Context& ctx, Commands& commands, Image& image, const SlabRead& read,
                                  ImageUse final_use, std::size_t readback_bytes = std::size_t(16) << 20);

}  // namespace vkvol::vk
