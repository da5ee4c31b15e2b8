// Command recording and submission: a primary command buffer (or a frame split into several
// chunks), submitted and waited on with a fence, plus an optional timestamp pair to time the GPU
// work.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <functional>
#include <vector>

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
  // Ends the buffer being recorded and begins another of the same use: the recording becomes a
  // sequence of chunks that can be submitted one at a time (submit_chunks_and_wait).
  Result<VkCommandBuffer> next_chunk();
  std::size_t chunk_count() const { return used_; }

  // Ends, submits every chunk at once, and waits for completion.
  Result<void> submit_and_wait();
  // The same, waiting for `wait` (before `wait_stage`) and signalling `signal` (binary
  // semaphores; either may be null).
  Result<void> submit_and_wait(VkSemaphore wait, VkPipelineStageFlags2 wait_stage, VkSemaphore signal);
  // Submits the last recorded (reusable) buffer again, unchanged, and waits for completion.
  Result<void> submit_again_and_wait();
  // As the two above, one chunk at a time: after chunk i completes, after_chunk(i + 1, count) is
  // called; when it returns false the rest is not submitted and the result is a Cancelled error.
  using AfterChunk = std::function<bool(std::size_t done, std::size_t count)>;
  Result<void> submit_chunks_and_wait(const AfterChunk& after_chunk);
  Result<void> submit_chunks_again_and_wait(const AfterChunk& after_chunk);

  // Brackets the GPU work to be timed; gpu_ms() is valid after submit_and_wait().
  void write_start_timestamp();
  void write_end_timestamp();
  double gpu_ms() const { return gpu_ms_; }

 private:
  Result<void> begin_buffer(VkCommandBuffer cmd);
  Result<void> end();
  // Submits chunks [first, last) and waits; reads the timestamps once the last chunk ran.
  Result<void> submit(std::size_t first, std::size_t last, VkSemaphore wait = VK_NULL_HANDLE,
                      VkPipelineStageFlags2 wait_stage = 0, VkSemaphore signal = VK_NULL_HANDLE);
  Result<void> submit_each(const AfterChunk& after_chunk);

  Context* ctx_ = nullptr;
  Unique<VkCommandPool> pool_;
  std::vector<VkCommandBuffer> buffers_;  // freed with the pool; the first used_ hold the recording
  std::size_t used_ = 0;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;  // the one being recorded
  Unique<VkFence> fence_;
  Unique<VkQueryPool> queries_;
  bool timed_ = false;
  bool reusable_ = false, ended_ = false;
  double gpu_ms_ = 0.0;
};

}  // namespace vkvol::vk
