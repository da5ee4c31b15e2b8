#include "render/transfer_texture.h"

#include <cstring>

#include "scene/preintegrated_table.h"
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

namespace {

Result<void> upload_square(vk::Context& ctx, vk::Commands& commands, vk::Image& image, int size,
                           const std::vector<glm::vec4>& entries) {
  const auto n = static_cast<std::uint32_t>(size);
  if (!image.get() || image.extent().width != n) {
    vk::ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_2D;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.extent = {n, n, 1};
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.what = "pre-integrated table";
    VKVOL_ASSIGN(image, vk::Image::create(ctx, desc));
  }
  std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(entries.data()), entries.size() * sizeof(glm::vec4));
  return vk::upload_image(ctx, commands, image, bytes, vk::ImageUse::SampledFragment);
}

}  // namespace

Result<void> PreintegratedTexture::update(vk::Context& ctx, vk::Commands& commands, const TransferTable& table) {
  if (valid() && source_ == table.entries) return {};
  const PreintegratedTable pre = preintegrate(table);
  VKVOL_TRY(upload_square(ctx, commands, image_, pre.size, pre.entries));
  source_ = table.entries;
  return {};
}

Result<void> PreintegratedTexture::ensure_bindable(vk::Context& ctx, vk::Commands& commands) {
  if (valid()) return {};
  source_.clear();
  return upload_square(ctx, commands, image_, 1, {glm::vec4(0.0f)});
}

glm::dvec2 TransferTexture::value_to_texcoord(const TransferTable& table) {
  // Entry i (at value domain_min + i/(n−1)·range) is texel centre (i + 0.5)/n.
  const double n = double(table.entries.size());
  const double range = table.domain_max - table.domain_min;
  const double scale = (n - 1.0) / (n * range);
  return {scale, 0.5 / n - table.domain_min * scale};
}

}  // namespace vkvol::render
