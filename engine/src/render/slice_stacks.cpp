#include "render/slice_stacks.h"

#include <cstring>
#include <string>
#include <vector>

#include "vk/buffer.h"
#include "vk/upload.h"

namespace vkvol::render {

namespace {

// stack layer l, texel (s, t) ← voxel with coordinate l along a, s along a+1, t along a+2.
template <std::size_t Bytes>
void transpose(const std::byte* volume, glm::ivec3 d, int a, std::byte* out) {
  const int u = (a + 1) % 3, v = (a + 2) % 3;
  const std::size_t stride[3] = {1, std::size_t(d.x), std::size_t(d.x) * std::size_t(d.y)};
  std::byte* dst = out;
  for (int l = 0; l < d[a]; ++l)
    for (int t = 0; t < d[v]; ++t)
      for (int s = 0; s < d[u]; ++s) {
        const std::size_t src = l * stride[a] + t * stride[v] + s * stride[u];
        std::memcpy(dst, volume + src * Bytes, Bytes);
        dst += Bytes;
      }
}

}  // namespace

Result<SliceStacks> SliceStacks::build(vk::Context& ctx, vk::Commands& commands, VolumeTexture& volume) {
  SliceStacks stacks;
  vk::Image& source = volume.image();
  const VkExtent3D e = source.extent();
  const glm::ivec3 d(int(e.width), int(e.height), int(e.depth));
  const std::size_t bytes_per_texel = vk::texel_bytes(source.format());
  const std::size_t volume_bytes = std::size_t(d.x) * std::size_t(d.y) * std::size_t(d.z) * bytes_per_texel;

  // The texture, not the host volume, is the source: the engine keeps no host copy of it.
  VKVOL_ASSIGN(vk::Buffer readback, vk::download_image(ctx, commands, source, vk::ImageUse::SampledFragment));
  const auto* texels = static_cast<const std::byte*>(readback.mapped());

  std::vector<std::byte> transposed(volume_bytes);
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    vk::ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_2D;
    desc.format = source.format();
    desc.extent = {std::uint32_t(d[u]), std::uint32_t(d[v]), 1};
    desc.layers = std::uint32_t(d[a]);
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    const std::string what = std::string("axis-aligned slice stack ") + "xyz"[a] + " (" + std::to_string(d[a]) +
                             " layers of " + std::to_string(d[u]) + "x" + std::to_string(d[v]) + ")";
    desc.what = what.c_str();
    VKVOL_ASSIGN(stacks.stacks_[std::size_t(a)], vk::Image::create(ctx, desc));
    switch (bytes_per_texel) {
      case 1: transpose<1>(texels, d, a, transposed.data()); break;
      case 2: transpose<2>(texels, d, a, transposed.data()); break;
      default: transpose<4>(texels, d, a, transposed.data()); break;
    }
    VKVOL_TRY(vk::upload_image(ctx, commands, stacks.stacks_[std::size_t(a)], transposed,
                               vk::ImageUse::SampledFragment));
  }
  stacks.dims_ = d;
  stacks.bytes_ = 3 * std::uint64_t(volume_bytes);
  return stacks;
}

}  // namespace vkvol::render
