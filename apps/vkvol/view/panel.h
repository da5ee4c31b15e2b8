// The viewer window's panel (Dear ImGui): the histogram with the transfer function over it and
// its control points to drag, add (click), remove (right-click) and recolour; presets and save;
// light colour, intensity and phase g; translucency's blur; clip planes; the render plan. It shows
// the state and returns what the user changed as edit events (input_events.h), which the viewer
// records and applies like any input, so a session replays without the panel.
#pragma once

#include <string>
#include <vector>

#include "view/input_events.h"
#include "view/view_controller.h"
#include "vkvol/histogram.h"

namespace vkvol::cli::view {

class Panel {
 public:
  Panel(const Histogram& histogram, std::vector<std::string> presets);
  // Call between ImGui::NewFrame and ImGui::Render.
  std::vector<InputEvent> build(const ViewState& state, const std::string& status, const std::string& plan);
  bool visible = true;
  bool settling = false;  // its content changed height this frame: draw another to fit it

 private:
  void transfer_function_editor(const ViewState& state, std::vector<InputEvent>& edits);

  std::vector<float> log_counts_;  // the histogram, log(1 + count), normalised to 1
  double data_low_, data_high_;    // the span the histogram covers
  std::vector<std::string> presets_;
  int selected_ = -1;              // the control point the colour editor shows
  bool dragging_ = false;
  char save_path_[256] = "transfer_function.json";
  float last_content_end_ = 0.0f;
};

}  // namespace vkvol::cli::view
