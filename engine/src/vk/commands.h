// Command recording and submission: one primary command buffer, submitted and waited on with a
// fence, plus an optional timestamp pair to time the GPU work.
#pragma once

#include <vulkan/vulkan.h>

#include "vk/context.h"
#include "vk/unique.h"

namespace vkvol::vk {

class Commands {
 public:
  static Result<Commands> create(Context& ctx);

  // Resets and begins the command buffer; returns it for recording. A reusable buffer may be
  // submitted again with submit_again_and_wait() after its first submission.
  enum class Use { OneTime, Reusable };
  Result<VkCommandBuffer> begin(Use use = Use::OneTime);
  // Ends, submits, and waits for completion.
  Result<void> submit_and_wait();
  // Submits the last recorded (reusable) buffer again, unchanged, and waits for completion.
  Result<void> submit_again_and_wait();

  // Brackets the GPU work to be timed; gpu_ms() is valid after submit_and_wait().
  void write_start_timestamp();
  void write_end_timestamp();
  double gpu_ms() const { return gpu_ms_; }

 private:
  Result<void> submit();

  Context* ctx_ = nullptr;
  Unique<VkCommandPool> pool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;  // freed with the pool
  Unique<VkFence> fence_;
  Unique<VkQueryPool> queries_;
  bool timed_ = false;
  bool reusable_ = false, ended_ = false;
  double gpu_ms_ = 0.0;
};

}  // namespace vkvol::vk
