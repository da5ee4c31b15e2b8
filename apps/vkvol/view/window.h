// The viewer's window: GLFW and a Vulkan swapchain on an instance and device of the viewer's own,
// with the Engine put on them (vkvol/vulkan_interop.h). A frame is rendered by the engine into an
// offscreen float image, exactly the pixels Engine::render returns, and blitted (scaled when the
// frame is smaller than the window) to the swapchain image.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "view/input_events.h"
#include "vkvol/engine.h"
#include "vkvol/result.h"

namespace vkvol::cli::view {

struct WindowOptions {
  std::string title = "vkvol";
  int width = 512, height = 512;
  std::string device;     // as --device: a name substring or an index; empty: the first that presents
  bool validate = false;  // Khronos validation with synchronization validation on the viewer's instance
};

class Window {
 public:
  // Fails with a one-line error when there is no display (or no GLFW in this build), or no
  // device that can present to it.
  static Result<std::unique_ptr<Window>> open(const WindowOptions& options);
  virtual ~Window() = default;

  virtual Engine& engine() = 0;
  // The input since the last call, waiting up to `timeout_s` for some; moves between other events
  // are coalesced into the last position (what the frame will show). `record_input` false: only
  // the window's own changes are handled (a replay drives the input).
  virtual std::vector<InputEvent> poll(double timeout_s, double now_ms, bool record_input) = 0;
  // Renders a frame into the window's frame image, shown by the next present(); with `readback`,
  // also returns it as an Image (the pixels Engine::render returns).
  virtual Result<std::optional<Image>> render(const TransferFunction& tf, const Camera& camera,
                                              std::span<const Light> lights, const RenderSettings& settings,
                                              bool readback, RenderStats* stats) = 0;
  // Shows the last frame scaled to the window, with what `ui` draws over it (Dear ImGui calls,
  // made between the window's NewFrame and Render). Nothing while minimised.
  virtual Result<void> present(const std::function<void()>& ui) = 0;
  virtual void set_title(const std::string& title) = 0;
  // What a replayed event does to the window itself. resize() waits until the window has the size.
  virtual Result<void> resize(int width, int height) = 0;
  virtual void minimize(bool minimized) = 0;
  virtual bool close_requested() const = 0;
  virtual int swapchain_recreations() const = 0;
  virtual std::uint64_t validation_messages() const = 0;
};

}  // namespace vkvol::cli::view
