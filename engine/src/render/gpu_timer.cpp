#include "render/gpu_timer.h"

#include <vector>

#include "vk/check.h"

namespace vkvol::render {

Result<PassTimer> PassTimer::create(vk::Context& ctx, std::uint32_t max_passes) {
  if (!ctx.timestamps_supported()) return make_error(ErrorCode::Unsupported, "the device has no timestamps");
  PassTimer t;
  t.capacity_ = max_passes;
  t.kind_of_ = std::make_unique<PassKind[]>(max_passes);
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = 2 * max_passes;
  VkQueryPool pool = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateQueryPool(ctx.device(), &info, nullptr, &pool));
  t.pool_ = vk::Unique<VkQueryPool>(ctx.device(), pool, vkDestroyQueryPool);
  return t;
}

void PassTimer::reset(VkCommandBuffer cmd) {
  vkCmdResetQueryPool(cmd, pool_.get(), 0, 2 * capacity_);
  used_ = dropped_ = 0;
  open_ = false;
}

void PassTimer::begin(VkCommandBuffer cmd, PassKind kind) {
  if (used_ >= capacity_) {
    ++dropped_;
    return;
  }
  kind_of_[used_] = kind;
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, pool_.get(), 2 * used_);
  open_ = true;
}

void PassTimer::end(VkCommandBuffer cmd) {
  if (!open_) return;
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, pool_.get(), 2 * used_ + 1);
  ++used_;
  open_ = false;
}

Result<PassTimes> PassTimer::resolve(vk::Context& ctx) {
  PassTimes times;
  times.passes = used_;
  times.dropped = dropped_;
  if (used_ == 0) return times;
  std::vector<std::uint64_t> ticks(2 * std::size_t(used_));
  VKVOL_VK_CHECK(vkGetQueryPoolResults(ctx.device(), pool_.get(), 0, 2 * used_, ticks.size() * sizeof(std::uint64_t),
                                       ticks.data(), sizeof(std::uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double ms_per_tick = double(ctx.properties().limits.timestampPeriod) * 1e-6;
  for (std::uint32_t i = 0; i < used_; ++i) {
    const double ms = double(ticks[2 * i + 1] - ticks[2 * i]) * ms_per_tick;
    (kind_of_[i] == PassKind::Eye ? times.eye_ms : times.light_ms) += ms;
  }
  return times;
}

}  // namespace vkvol::render
