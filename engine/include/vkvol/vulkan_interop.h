// vkvol inside a Vulkan application: an Engine on the application's own instance, device and
// queue, rendering into the application's own VkImage (in the spirit of a shared context).
//
//   vkvol::VulkanDevice shared{instance, physical_device, device, queue, queue_family};
//   auto engine = vkvol::create_engine(shared);
//   engine->set_volume(volume);
//   vkvol::render_to_image(*engine, tf, camera, lights, settings,
//                          {image, VK_FORMAT_R8G8B8A8_UNORM, w, h, VK_IMAGE_LAYOUT_UNDEFINED,
//                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, acquired, rendered});
//
// The only public header that needs the Vulkan headers.
#pragma once

#include <vulkan/vulkan.h>

#include <span>

#include "vkvol/engine.h"

namespace vkvol {

// The application's Vulkan objects, which it keeps owning: the Engine destroys only what it made
// (and must be destroyed before the device). Requirements: a Vulkan 1.3 physical device; the
// device created with the Vulkan 1.3 features dynamicRendering, synchronization2 and maintenance4
// enabled; a queue of `queue_family`, which must support graphics and compute. The engine submits
// to `queue` from inside its calls, so the application must not use that queue on another thread
// meanwhile (Vulkan's external synchronisation of a queue). Validation messages go to the
// application's own messenger, if it made one (EngineOptions::validate and
// on_validation_message do not apply).
struct VulkanDevice {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
};

// Checks the physical device and queue family against the requirements above (it cannot see
// which features the device was created with: that is the application's part).
Result<Engine> create_engine(const VulkanDevice& shared);

// An image of the application's that a render writes: every pixel, the frame composited over the
// settings' background as Engine::render returns it (linear premultiplied; an *_SRGB format
// encodes on store, a UNORM one quantises). It must be a 2D colour image of the settings' width
// and height, created with VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, in a format the device can render
// to, on the engine's device, usable by the queue family given at creation (no ownership transfer
// is made).
struct VulkanImageTarget {
  VkImage image = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  int width = 0, height = 0;
  VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED;  // its layout when the write starts; UNDEFINED discards
  VkImageLayout new_layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;  // the layout it is left in
  // Optional binary semaphores: the write waits for `wait` (signalled by the application, e.g. a
  // swapchain acquire) before it touches the image, and signals `signal` once the image is written.
  VkSemaphore wait = VK_NULL_HANDLE;
  VkSemaphore signal = VK_NULL_HANDLE;
};

// Renders a frame as Engine::render does and writes it into `target`. Returns once the device has
// finished (the engine waits on a fence of its own), so the image may be used right away on this
// queue; `signal` serves work on other queues or a present. On an error before the write is
// submitted the image is untouched and no semaphore is waited on or signalled.
Result<void> render_to_image(Engine& engine, const TransferFunction& tf, const Camera& camera,
                             std::span<const Light> lights, const RenderSettings& settings,
                             const VulkanImageTarget& target, RenderStats* stats = nullptr);

}  // namespace vkvol
