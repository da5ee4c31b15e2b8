// Timestamps around each pass of a frame, summed per kind of pass (eye, light), so the bench can
// say where a frame's GPU time goes. Each timestamp waits for the work before it (BOTTOM_OF_PIPE);
// on a device that runs passes one after another (lavapipe) the sums are exact, elsewhere they
// include the overlap between passes.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>

#include "vk/context.h"
#include "vk/unique.h"

namespace vkvol::render {

enum class PassKind { Eye, Light };

struct PassTimes {
  double eye_ms = 0.0, light_ms = 0.0;
  std::uint32_t passes = 0, dropped = 0;  // dropped: passes beyond the pool's capacity
};

class PassTimer {
 public:
  // Fails with Unsupported when the device has no timestamps on its queue.
  static Result<PassTimer> create(vk::Context& ctx, std::uint32_t max_passes);

  // Records the pool reset; outside any rendering scope, before the first begin().
  void reset(VkCommandBuffer cmd);
  // Bracket one pass (outside its rendering scope). Passes past the capacity go untimed.
  void begin(VkCommandBuffer cmd, PassKind kind);
  void end(VkCommandBuffer cmd);
  // Reads the timestamps once the submission has completed.
  Result<PassTimes> resolve(vk::Context& ctx);

 private:
  vk::Unique<VkQueryPool> pool_;
  std::uint32_t capacity_ = 0, used_ = 0, dropped_ = 0;
  bool open_ = false;
  std::unique_ptr<PassKind[]> kind_of_;
};

}  // namespace vkvol::render
