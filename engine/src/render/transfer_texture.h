// The baked transfer table as a 1D RGBA32F texture: (r, g, b, σ) per entry. Re-uploaded only
// when the table changes.
#pragma once

#include <vector>

#include "vk/commands.h"
#include "vk/image.h"
#include "vkvol/transfer_function.h"

namespace vkvol::render {

class TransferTexture {
 public:
  // Leaves the image in SampledFragment use.
  Result<void> update(vk::Context& ctx, vk::Commands& commands, const TransferTable& table) {
    return update(ctx, commands, table.entries);
  }
  // Any table with the same placement (the indirect extinction table of translucency).
  Result<void> update(vk::Context& ctx, vk::Commands& commands, const std::vector<glm::vec4>& entries);
  vk::Image& image() { return image_; }
  bool valid() const { return static_cast<bool>(image_.get()); }
  // Set when update() replaced the image (descriptors must be rewritten).
  bool image_replaced() const { return replaced_; }

  // Table coordinate of the texture = data value · x + y, for a table of `size` entries at texel
  // centres spanning [domain_min, domain_max].
  static glm::dvec2 value_to_texcoord(const TransferTable& table);

 private:
  vk::Image image_;
  std::vector<glm::vec4> uploaded_;
  bool replaced_ = false;
};

// The pre-integrated table (scene/preintegrated_table.h) of a transfer table as a 2D RGBA32F
// texture, (front, back) → ((σc)‾, σ̄), at the same texel placement as the 1D table on both axes
// (value_to_texcoord). Rebuilt and re-uploaded only when the transfer table changes.
class PreintegratedTexture {
 public:
  // Leaves the image in SampledFragment use.
  Result<void> update(vk::Context& ctx, vk::Commands& commands, const TransferTable& table);
  // A frame that does not pre-integrate still binds a 2D image where the shaders declare the
  // table (their pre-integrated branch is specialised away but stays in the module): a 1×1
  // stand-in when no table was ever built.
  Result<void> ensure_bindable(vk::Context& ctx, vk::Commands& commands);
  vk::Image& image() { return image_; }
  bool valid() const { return static_cast<bool>(image_.get()); }

 private:
  vk::Image image_;
  std::vector<glm::vec4> source_;  // the transfer table it was built from
};

}  // namespace vkvol::render
