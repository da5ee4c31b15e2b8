// What the viewer shows and how input changes it: the camera, the lights and the render settings,
// moved by the events of input_events.h and nothing else (no window, no clock), so a recording
// replays to the same states, and so the same frames, with or without a window.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "view/input_events.h"
#include "vkvol/camera.h"
#include "vkvol/light.h"
#include "vkvol/math.h"
#include "vkvol/render_settings.h"
#include "vkvol/scene.h"
#include "vkvol/transfer_function.h"

namespace vkvol::cli::view {

struct ViewState {
  TransferFunction tf;
  Camera camera;
  std::vector<Light> lights;  // the first one is the one a light drag moves
  RenderSettings settings;    // the full frame's; width x height is the window's size
  bool operator==(const ViewState&) const = default;
};

// What an event asks of the viewer beyond the state change.
struct Effect {
  bool changed = false;     // the state changed: a new frame is due
  bool screenshot = false;  // write the full frame to the screenshot file
  bool quit = false;
  std::optional<bool> minimized;  // the window was minimised (true) or restored (false)
  std::optional<std::string> save_tf;  // write the transfer function to this path
  bool toggle_panel = false;
  std::string message;            // what changed, for the status line ("technique half-angle")
  std::string refused;            // why an edit could not apply (the state is unchanged)
};

class ViewController {
 public:
  // `camera_for_view` gives the camera looking at one side (keys 1-6); `canonical` returns the
  // camera `vkvol render` makes from the same position, target, up and framing (so a screenshot's
  // command line reproduces the frame bit for bit).
  // `preset` makes a named preset for the volume (the panel's preset list).
  ViewController(ViewState initial, std::function<Result<Camera>(View, const Camera&)> camera_for_view,
                 std::function<Camera(const Camera&, double aspect)> canonical, bool oriented,
                 std::function<Result<TransferFunction>(const std::string&)> preset = {});

  Effect apply(const InputEvent& event);
  const ViewState& state() const { return state_; }

  // Radians of orbit or light turn per window width dragged.
  static constexpr double kTurnPerWidth = 3.14159265358979323846;
  static constexpr double kZoomPerStep = 0.9;  // distance (or ortho height) factor per wheel step in
  static constexpr double kSliceStep = 1.25;   // "+" and "-" multiply or divide the slice count by this
  static constexpr int kMinSlices = 8;

 private:
  void orbit(double dx, double dy);
  void turn_light(double dx, double dy);
  void pan(double dx, double dy);
  void zoom(double factor);
  void canonicalise();
  // A panel edit; the message says why one was refused (and the state is left as it was).
  std::string edit(const InputEvent& e, Effect& effect);

  ViewState initial_, state_;
  std::function<Result<Camera>(View, const Camera&)> camera_for_view_;
  std::function<Camera(const Camera&, double)> canonical_;
  bool oriented_;
  std::function<Result<TransferFunction>(const std::string&)> preset_;
  std::optional<Button> dragging_;
  bool light_drag_ = false;
  double last_x_ = 0.0, last_y_ = 0.0;
};

// The views keys 1 to 6 select: the patient's sides of an oriented volume, else the box's.
View view_for_key(int key, bool oriented);

}  // namespace vkvol::cli::view
