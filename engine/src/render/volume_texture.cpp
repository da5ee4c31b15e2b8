#include "render/volume_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "render/formats.h"
#include "vk/check.h"
#include "vk/upload.h"

namespace vkvol::render {

namespace {

bool filters_linearly(vk::Context& ctx, VkFormat format) {
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), format, &fp);
  return (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
}

// One row of data values as texels of `format`: value = texel · scale + bias for the unorm formats.
void encode_row(VkFormat format, double bias, const double* values, int n, std::byte* out) {
  switch (format) {
    case VK_FORMAT_R8_UNORM:
      for (int i = 0; i < n; ++i) out[i] = std::byte(std::uint8_t(values[i] - bias));
      return;
    case VK_FORMAT_R16_UNORM:
      for (int i = 0; i < n; ++i) {
        const auto t = std::uint16_t(values[i] - bias);
        std::memcpy(out + 2 * i, &t, 2);
      }
      return;
    case VK_FORMAT_R16_SFLOAT:
      for (int i = 0; i < n; ++i) {
        const std::uint16_t t = glm::packHalf1x16(float(values[i]));
        std::memcpy(out + 2 * i, &t, 2);
      }
      return;
    default: {
      constexpr double kMax = std::numeric_limits<float>::max();
      for (int i = 0; i < n; ++i) {
        const auto t = float(std::clamp(values[i], -kMax, kMax));
        std::memcpy(out + 4 * i, &t, 4);
      }
      return;
    }
  }
}

}  // namespace

Result<VolumeTexture> VolumeTexture::upload(vk::Context& ctx, vk::Commands& commands, const VoxelRows& volume) {
  VolumeTexture t;
  const VolumeView& view = volume.view();
  VkFormat format = vk_format(plan::volume_format(view.type));
  if (!filters_linearly(ctx, format)) format = VK_FORMAT_R32_SFLOAT;  // exact for every 8- and 16-bit type
  if (!filters_linearly(ctx, format))
    return make_error(ErrorCode::Unsupported, std::string("device cannot filter ") + to_string(view.type) +
                                                  " volumes linearly (not even as 32-bit float)");
  if (format == VK_FORMAT_R8_UNORM) {
    t.sample_scale_ = 255.0;
    // Signed types are offset to unorm (SNORM would merge the two most negative values).
    t.sample_bias_ = view.type == ElementType::Int8 ? -128.0 : 0.0;
  } else if (format == VK_FORMAT_R16_UNORM) {
    t.sample_scale_ = 65535.0;
    t.sample_bias_ = view.type == ElementType::Int16 ? -32768.0 : 0.0;
  }

  const glm::ivec3 d = view.dims;
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_3D;
  desc.format = format;
  desc.extent = {std::uint32_t(d.x), std::uint32_t(d.y), std::uint32_t(d.z)};
  // TransferSrc: the axis-aligned slice stacks are built from this texture.
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const std::string what = "volume " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) +
                           " " + to_string(view.type);
  desc.what = what.c_str();
  VKVOL_ASSIGN(t.image_, vk::Image::create(ctx, desc));
  // Encoded a slab at a time straight from the caller's memory: no whole-volume copy on the host.
  const std::size_t row_bytes = std::size_t(d.x) * vk::texel_bytes(format);
  std::vector<double> values(std::size_t(d.x));
  auto fill = [&](int z0, int z1, std::span<std::byte> dst) {
    std::byte* out = dst.data();
    for (int k = z0; k < z1; ++k)
      for (int j = 0; j < d.y; ++j, out += row_bytes) {
        volume.read(j, k, values.data());
        encode_row(format, t.sample_bias_, values.data(), d.x, out);
      }
  };
  // Staging of a sixteenth of the texture (1 to 16 MiB): on a CPU driver the texture is host memory
  // already, so what an upload adds on top stays a small fraction of the volume.
  const std::size_t texture_bytes = row_bytes * std::size_t(d.y) * std::size_t(d.z);
  const std::size_t staging_bytes = std::clamp(texture_bytes / 16, std::size_t(1) << 20, std::size_t(16) << 20);
  VKVOL_TRY(vk::upload_image_slabs(ctx, commands, t.image_, fill, vk::ImageUse::SampledFragment, staging_bytes));

  t.bounds_ = view.bounds();
  t.value_min_ = volume.range().min;
  t.value_max_ = volume.range().max;
  const glm::dvec3 dims(d);
  t.texel_scale_ = 1.0 / (view.spacing * dims);
  t.texel_offset_ = (0.5 - view.origin / view.spacing) / dims;
  t.inverse_spacing_ = 1.0 / view.spacing;
  return t;
}

}  // namespace vkvol::render
