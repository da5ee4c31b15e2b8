#include "render/volume_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "vk/check.h"
#include "vk/upload.h"

namespace vkvol::render {

Result<VolumeTexture> VolumeTexture::upload(vk::Context& ctx, vk::Commands& commands, const Volume& volume) {
  VolumeTexture t;
  VkFormat format = VK_FORMAT_R32_SFLOAT;
  std::vector<std::byte> shifted;  // int16 offset, or float32 with non-finite voxels replaced
  double finite_min = volume.value_min(), finite_max = volume.value_max();
  std::span<const std::byte> texels(volume.data(), volume.size_bytes());
  switch (volume.type()) {
    case VoxelType::UInt8:
      format = VK_FORMAT_R8_UNORM;
      t.sample_scale_ = 255.0;
      break;
    case VoxelType::UInt16:
      format = VK_FORMAT_R16_UNORM;
      t.sample_scale_ = 65535.0;
      break;
    case VoxelType::Int16: {
      // SNORM would merge −32768 and −32767; an offset to UNORM keeps every value distinct.
      format = VK_FORMAT_R16_UNORM;
      t.sample_scale_ = 65535.0;
      t.sample_bias_ = -32768.0;
      shifted.resize(volume.size_bytes());
      const auto* src = reinterpret_cast<const std::int16_t*>(volume.data());
      auto* dst = reinterpret_cast<std::uint16_t*>(shifted.data());
      for (std::size_t i = 0; i < volume.voxel_count(); ++i)
        dst[i] = static_cast<std::uint16_t>(static_cast<std::int32_t>(src[i]) + 32768);
      texels = shifted;
      break;
    }
    case VoxelType::Float32: {
      format = VK_FORMAT_R32_SFLOAT;
      // The loaders' rule for volumes built in memory: NaN and -Inf become the finite minimum,
      // +Inf the finite maximum (all 0 when nothing is finite), so no sample or table lookup
      // can turn an image NaN.
      const auto* src = reinterpret_cast<const float*>(volume.data());
      const std::size_t n = volume.voxel_count();
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      bool any_bad = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(src[i])) {
          lo = std::min(lo, src[i]);
          hi = std::max(hi, src[i]);
        } else {
          any_bad = true;
        }
      }
      if (!any_bad) break;
      if (lo > hi) lo = hi = 0.0f;
      shifted.resize(volume.size_bytes());
      auto* dst = reinterpret_cast<float*>(shifted.data());
      for (std::size_t i = 0; i < n; ++i)
        dst[i] = std::isfinite(src[i]) ? src[i] : src[i] == std::numeric_limits<float>::infinity() ? hi : lo;
      texels = shifted;
      finite_min = lo;
      finite_max = hi;
      break;
    }
  }

  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), format, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
    return make_error(ErrorCode::Unsupported, std::string("device cannot filter ") + to_string(volume.type()) +
                                                  " 3D textures linearly");

  const glm::ivec3 d = volume.dims();
  vk::ImageDesc desc;
  desc.type = VK_IMAGE_TYPE_3D;
  desc.format = format;
  desc.extent = {std::uint32_t(d.x), std::uint32_t(d.y), std::uint32_t(d.z)};
  // TransferSrc: the axis-aligned slice stacks are built from this texture.
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const std::string what = "volume " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) +
                           " " + to_string(volume.type());
  desc.what = what.c_str();
  VKVOL_ASSIGN(t.image_, vk::Image::create(ctx, desc));
  VKVOL_TRY(vk::upload_image(ctx, commands, t.image_, texels, vk::ImageUse::SampledFragment));

  t.bounds_ = volume.bounds();
  t.value_min_ = finite_min;
  t.value_max_ = finite_max;
  const glm::dvec3 dims(d);
  t.texel_scale_ = 1.0 / (volume.spacing() * dims);
  t.texel_offset_ = (0.5 - volume.origin() / volume.spacing()) / dims;
  t.inverse_spacing_ = 1.0 / volume.spacing();
  return t;
}

}  // namespace vkvol::render
