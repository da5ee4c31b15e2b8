#include "render/volume_texture.h"

#include <cstdint>
#include <cstring>
#include <vector>

#include "vk/check.h"
#include "vk/upload.h"

namespace vkvol::render {

Result<VolumeTexture> VolumeTexture::upload(vk::Context& ctx, vk::Commands& commands, const Volume& volume) {
  VolumeTexture t;
  VkFormat format = VK_FORMAT_R32_SFLOAT;
  std::vector<std::byte> shifted;  // only for int16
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
    case VoxelType::Float32: format = VK_FORMAT_R32_SFLOAT; break;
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
  t.value_min_ = volume.value_min();
  t.value_max_ = volume.value_max();
  const glm::dvec3 dims(d);
  t.texel_scale_ = 1.0 / (volume.spacing() * dims);
  t.texel_offset_ = (0.5 - volume.origin() / volume.spacing()) / dims;
  return t;
}

}  // namespace vkvol::render
