// What a render will do, derived from the scene before recording (Engine::plan, `--explain`): the
// technique that records, its terms and why each is on or off, the passes and draws, and every
// device resource with its size. With pruning (the default) the engine drops every term that is
// exactly zero for the scene: the image is the full model's to within float rounding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vkvol/render_settings.h"

namespace vkvol {

struct PlanTerm {
  std::string name;    // "surface shading", "indirect light", "light passes", …
  bool on = false;
  std::string reason;  // why it is on or off
};

struct PlanBuffer {
  std::string name;    // "eye buffer", "light buffer", "volume", …
  std::string format;  // Vulkan format without the VK_FORMAT_ prefix
  int width = 0, height = 1, depth = 1;
  int count = 1;       // images of this kind (the translucent light buffers ping-pong: 2)
  std::uint64_t bytes = 0;  // texel bytes of all `count` images
};

struct RenderPlan {
  Technique requested = Technique::ViewAligned;  // RenderSettings::technique
  Technique technique = Technique::ViewAligned;  // the path that records (translucent may run as half-angle)
  Precision precision = Precision::Float16;      // the eye and light buffers' (Auto made concrete)
  bool pruned = true;                            // pruning on (EngineTuning::prune)
  bool surface_shading = false;  // lit techniques: the gradient volume and the S term
  bool indirect_light = false;   // translucent: chromatic/blurred indirect light, two light buffers
  bool light_passes = false;     // lit techniques: a light pass after every eye pass but the last
  bool early_termination = false;  // eye passes front to back, saturated pixels stencilled out
  bool preintegrated = false;      // view-aligned, half-angle: pre-integrated classification
  int eye_passes_per_slice = 1, light_passes_per_slice = 0;
  int slices = 0;                // planned across the volume's box
  int slices_drawn = 0;          // of those, the ones that meet the tight box (drawn)
  double drawn_box_fraction = 1.0;
  int eye_draws = 0, light_draws = 0;  // passes recorded over the frame
  std::vector<PlanTerm> terms;
  std::vector<PlanBuffer> buffers;
  std::uint64_t device_bytes = 0;  // sum of `buffers`
};

}  // namespace vkvol
