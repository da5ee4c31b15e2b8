#include "vk/commands.h"

#include <cstdint>
#include <limits>
#include <string>

#include "vk/check.h"

namespace vkvol::vk {

Result<Commands> Commands::create(Context& ctx) {
  Commands c;
  c.ctx_ = &ctx;
  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = ctx.queue_family();
  VkCommandPool pool = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateCommandPool(ctx.device(), &pool_info, nullptr, &pool));
  c.pool_ = Unique<VkCommandPool>(ctx.device(), pool, vkDestroyCommandPool);

  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer first = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &first));
  c.buffers_.push_back(first);

  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  VKVOL_VK_CHECK(vkCreateFence(ctx.device(), &fence_info, nullptr, &fence));
  c.fence_ = Unique<VkFence>(ctx.device(), fence, vkDestroyFence);

  if (ctx.timestamps_supported()) {
    VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = 2;
    VkQueryPool qp = VK_NULL_HANDLE;
    VKVOL_VK_CHECK(vkCreateQueryPool(ctx.device(), &q, nullptr, &qp));
    c.queries_ = Unique<VkQueryPool>(ctx.device(), qp, vkDestroyQueryPool);
  }
  return c;
}

Result<void> Commands::begin_buffer(VkCommandBuffer cmd) {
  VKVOL_VK_CHECK(vkResetCommandBuffer(cmd, 0));
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = reusable_ ? 0 : VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VKVOL_VK_CHECK(vkBeginCommandBuffer(cmd, &info));
  cmd_ = cmd;
  return {};
}

Result<VkCommandBuffer> Commands::begin(Use use) {
  reusable_ = use == Use::Reusable;
  ended_ = false;
  timed_ = false;
  gpu_ms_ = 0.0;
  used_ = 1;
  VKVOL_TRY(begin_buffer(buffers_[0]));
  if (queries_) vkCmdResetQueryPool(cmd_, queries_.get(), 0, 2);
  return cmd_;
}

Result<VkCommandBuffer> Commands::next_chunk() {
  VKVOL_VK_CHECK(vkEndCommandBuffer(cmd_));
  if (used_ == buffers_.size()) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool_.get();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer more = VK_NULL_HANDLE;
    VKVOL_VK_CHECK(vkAllocateCommandBuffers(ctx_->device(), &alloc, &more));
    buffers_.push_back(more);
  }
  VKVOL_TRY(begin_buffer(buffers_[used_++]));
  return cmd_;
}

void Commands::write_start_timestamp() {
  if (queries_) vkCmdWriteTimestamp2(cmd_, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, queries_.get(), 0);
}

void Commands::write_end_timestamp() {
  if (!queries_) return;
  vkCmdWriteTimestamp2(cmd_, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, queries_.get(), 1);
  timed_ = true;
}

Result<void> Commands::end() {
  VKVOL_VK_CHECK(vkEndCommandBuffer(cmd_));
  ended_ = true;
  return {};
}

Result<void> Commands::submit_and_wait() {
  VKVOL_TRY(end());
  return submit(0, used_);
}

Result<void> Commands::submit_and_wait(VkSemaphore wait, VkPipelineStageFlags2 wait_stage, VkSemaphore signal) {
  VKVOL_TRY(end());
  return submit(0, used_, wait, wait_stage, signal);
}

Result<void> Commands::submit_again_and_wait() {
  if (!ended_ || !reusable_)
    return make_error(ErrorCode::Internal, "command buffer submitted again without being recorded as reusable");
  return submit(0, used_);
}

Result<void> Commands::submit_chunks_and_wait(const AfterChunk& after_chunk) {
  VKVOL_TRY(end());
  return submit_each(after_chunk);
}

Result<void> Commands::submit_chunks_again_and_wait(const AfterChunk& after_chunk) {
  if (!ended_ || !reusable_)
    return make_error(ErrorCode::Internal, "command buffer submitted again without being recorded as reusable");
  return submit_each(after_chunk);
}

Result<void> Commands::submit_each(const AfterChunk& after_chunk) {
  for (std::size_t i = 0; i < used_; ++i) {
    VKVOL_TRY(submit(i, i + 1));
    if (!after_chunk(i + 1, used_) && i + 1 < used_)
      return make_error(ErrorCode::Cancelled, "the render was cancelled after " + std::to_string(i + 1) + " of " +
                                                  std::to_string(used_) + " chunks");
  }
  return {};
}

Result<void> Commands::submit(std::size_t first, std::size_t last, VkSemaphore wait, VkPipelineStageFlags2 wait_stage,
                              VkSemaphore signal) {
  std::vector<VkCommandBufferSubmitInfo> infos;
  for (std::size_t i = first; i < last; ++i) {
    VkCommandBufferSubmitInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    info.commandBuffer = buffers_[i];
    infos.push_back(info);
  }
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = std::uint32_t(infos.size());
  submit.pCommandBufferInfos = infos.data();
  VkSemaphoreSubmitInfo waits{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}, signals{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  if (wait) {
    waits.semaphore = wait;
    waits.stageMask = wait_stage;
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &waits;
  }
  if (signal) {
    signals.semaphore = signal;
    signals.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signals;
  }
  VKVOL_VK_CHECK(vkQueueSubmit2(ctx_->queue(), 1, &submit, fence_.get()));
  VkFence fence = fence_.get();
  VKVOL_VK_CHECK(vkWaitForFences(ctx_->device(), 1, &fence, VK_TRUE, std::numeric_limits<std::uint64_t>::max()));
  VKVOL_VK_CHECK(vkResetFences(ctx_->device(), 1, &fence));
  if (timed_ && last == used_) {
    std::uint64_t ticks[2] = {0, 0};
    VKVOL_VK_CHECK(vkGetQueryPoolResults(ctx_->device(), queries_.get(), 0, 2, sizeof(ticks), ticks,
                                         sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    gpu_ms_ = double(ticks[1] - ticks[0]) * double(ctx_->properties().limits.timestampPeriod) * 1e-6;
  }
  return {};
}

}  // namespace vkvol::vk
