// The viewer's input as data: what a window delivers (buttons, cursor, wheel, keys, resizes) in
// one form, recorded to a JSON file and replayed from it, so a session replays to the same frames
// with or without a window (`vkvol view --record`, `--events`).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "vkvol/math.h"
#include "vkvol/result.h"

namespace vkvol::cli::view {

enum class Button { Left, Middle, Right };

struct InputEvent {
  enum class Type { Press, Release, Move, Scroll, Key, Resize, Minimize, Restore, Close, Edit };
  Type type = Type::Move;
  double t_ms = 0.0;  // since the viewer started; events at one time are one batch (one frame)
  // Press, Release: which button; Press also whether shift (a light drag) was held.
  Button button = Button::Left;
  bool shift = false;
  double x = 0.0, y = 0.0;  // Press, Release, Move: the cursor in window pixels, (0, 0) top left
  double scroll = 0.0;      // Scroll: wheel steps, positive away from the user (zooms in)
  std::string key;          // Key: "1".."6", "t", "p", "+", "-", "s", "r", "q" (see view_command's help)
  int width = 0, height = 0;  // Resize: the new window size in pixels
  // Edit: a change made in the panel, as what it changes rather than the clicks that made it, so
  // it replays without the panel. `what` (with the fields it reads):
  //   tf-point (index, value, alpha)  tf-color (index, color)  tf-transport (index, color)
  //   tf-add (value, alpha)  tf-remove (index)  indirect-model (name: kniss or physical)
  //   tf-preset (name)  tf-save (name: a path)  light-color (color)  light-intensity (value)
  //   phase-g (value)  blur-angle (value, degrees)  surface-weight (value)
  //   clip-add (a plane through the target, facing the eye)  clip-offset (index, value)  clip-remove (index)
  std::string what, name;
  int index = 0;
  double value = 0.0, alpha = 0.0;
  glm::dvec3 color{0.0};
  bool operator==(const InputEvent&) const = default;
};

const char* to_string(InputEvent::Type type);
// The panel's edit kinds, as `what` names them.
std::span<const char* const> edit_kinds();

// {"events": [{"t": 0, "type": "press", "button": "left", "x": 10, "y": 20}, ...]}, times
// non-decreasing. Every error names the event and the field.
Result<std::vector<InputEvent>> parse_events(const std::string& json_text, const std::string& source);
Result<std::vector<InputEvent>> read_events(const std::string& path);
std::string events_json(const std::vector<InputEvent>& events);

}  // namespace vkvol::cli::view
