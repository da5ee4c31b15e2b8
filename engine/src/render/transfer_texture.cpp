#include "render/transfer_texture.h"

#include <cstring>

#include "vk/upload.h"

namespace vkvol::render {

Result<void> TransferTexture::update(vk::Context& ctx, vk::Commands& commands, const std::vector<glm::vec4>& entries) {
  replaced_ = false;
  if (valid() && uploaded_ == entries) return {};
  const auto size = static_cast<std::uint32_t>(entries.size());
  if (!valid() || image_.extent().width != size) {
    vk::ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_1D;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.extent = {size, 1, 1};
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.what = "transfer table";
    VKVOL_ASSIGN(image_, vk::Image::create(ctx, desc));
    replaced_ = true;
  }
  std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(entries.data()),
                                   entries.size() * sizeof(glm::vec4));
  VKVOL_TRY(vk::upload_image(ctx, commands, image_, bytes, vk::ImageUse::SampledFragment));
  uploaded_ = entries;
  return {};
}

glm::dvec2 TransferTexture::value_to_texcoord(const TransferTable& table) {
  // Entry i (at value domain_min + i/(n−1)·range) is texel centre (i + 0.5)/n.
  const double n = double(table.entries.size());
  const double range = table.domain_max - table.domain_min;
  const double scale = (n - 1.0) / (n * range);
  return {scale, 0.5 / n - table.domain_min * scale};
}

}  // namespace vkvol::render
