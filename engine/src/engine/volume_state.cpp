#include "engine/volume_state.h"

#include "render/formats.h"

namespace vkvol {

Result<VolumeState> VolumeState::upload(vk::Context& ctx, vk::Commands& commands, const VolumeView& volume) {
  VolumeState s;
  const VoxelRows rows(volume);
  VKVOL_ASSIGN(s.texture_, render::VolumeTexture::upload(ctx, commands, rows));
  s.desc_ = plan::describe(volume);
  // The format the device took (it may have fallen back to float), for the plan's account.
  if (auto format = render::texel_format(s.texture_.image().format())) s.desc_.format = *format;
  s.bricks_ = slicing::compute_brick_ranges(rows);
  s.coarse_ = plan::CoarseVolume::average(rows);
  return s;
}

slicing::SliceRegion VolumeState::draw_region(const TransferTable& baked, const EngineTuning& tuning) {
  if (!tuning.tight_bounds || bricks_.empty()) return desc_.bounds;
  if (bounds_table_.empty() || baked.entries != bounds_table_) {
    bounds_ = slicing::tight_data_bounds(bricks_, baked);
    bounds_table_ = baked.entries;
  }
  if (!tuning.brick_skipping || !bounds_.has_data) return bounds_.box;
  return {bounds_.box, bounds_.hull_bricks, bounds_.brick_size_world};
}

const slicing::DataBounds* VolumeState::bounds(const EngineTuning& tuning) const {
  return tuning.tight_bounds && !bricks_.empty() ? &bounds_ : nullptr;
}

Result<void> VolumeState::prepare(vk::Context& ctx, vk::Commands& commands, const plan::FramePlan& plan) {
  if (plan.resource(plan::Resource::GradientVolume) && !gradient_) {
    VKVOL_ASSIGN(auto computed, render::GradientVolume::compute(ctx, commands, texture_));
    gradient_.emplace(std::move(computed));
  }
  if (plan.resource(plan::Resource::AxisStacks) && !stacks_) {
    VKVOL_ASSIGN(auto built, render::SliceStacks::build(ctx, commands, texture_));
    stacks_.emplace(std::move(built));
  }
  return {};
}

}  // namespace vkvol
