// The current volume on the device and everything derived from it, kept until the volume
// changes: the texture, the brick ranges and coarse copy (CPU, for tight bounds and the
// termination estimate), the visible bounds of the last transfer table, and the gradient volume
// and axis-aligned stacks once a plan asked for them.
#pragma once

#include <optional>
#include <vector>

#include "plan/frame_plan.h"
#include "render/gradient_volume.h"
#include "render/slice_stacks.h"
#include "render/volume_texture.h"
#include "slicing/data_bounds.h"
#include "vkvol/diagnostics.h"
#include "vkvol/volume_view.h"

namespace vkvol {

class VolumeState {
 public:
  // Reads `volume` only during this call.
  static Result<VolumeState> upload(vk::Context& ctx, vk::Commands& commands, const VolumeView& volume);

  render::VolumeTexture& texture() { return texture_; }
  const plan::VolumeDesc& desc() const { return desc_; }
  const plan::CoarseVolume& coarse() const { return coarse_; }

  // Where slices are drawn for this table: the visible data's box and hull bricks as the tuning
  // allows (the volume's box when tight bounds are off). The bounds are recomputed only when the
  // table changes; the region points into them.
  slicing::SliceRegion draw_region(const TransferTable& baked, const EngineTuning& tuning);
  // The bounds behind the last draw_region, for the plan's account; null with tight bounds off.
  const slicing::DataBounds* bounds(const EngineTuning& tuning) const;

  // Builds what the plan needs of the volume and is not built yet: the gradient volume (surface
  // shading) and the slice stacks (axis-aligned), each through `commands` before the frame's own
  // recording starts.
  Result<void> prepare(vk::Context& ctx, vk::Commands& commands, const plan::FramePlan& plan);
  render::GradientVolume* gradient() { return gradient_ ? &*gradient_ : nullptr; }
  render::SliceStacks* stacks() { return stacks_ ? &*stacks_ : nullptr; }

 private:
  render::VolumeTexture texture_;
  plan::VolumeDesc desc_;
  slicing::BrickRanges bricks_;
  plan::CoarseVolume coarse_;
  std::vector<glm::vec4> bounds_table_;  // the table `bounds_` was computed for
  slicing::DataBounds bounds_;
  std::optional<render::GradientVolume> gradient_;
  std::optional<render::SliceStacks> stacks_;
};

}  // namespace vkvol
