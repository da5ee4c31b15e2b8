// Engine: the Vulkan renderer. Owns the device, the uploaded volume and the pipelines.
//
//   auto engine = vkvol::Engine::create({});
//   engine->set_volume(volume);
//   auto image = engine->render(tf, camera, settings);
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/image.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol {

struct DeviceInfo {
  int index = 0;
  std::string name;
  std::string type;       // "discrete", "integrated", "virtual", "cpu", "other"
  std::string api_version;
  std::string driver;
  std::uint64_t device_local_bytes = 0;
  std::uint32_t max_image_dimension_3d = 0;
  std::uint32_t max_image_array_layers = 0;  // the axis-aligned slice stacks are 2D arrays
};

struct EngineOptions {
  // Device by name substring or index; empty: $VKVOL_DEVICE, else discrete > integrated > cpu.
  std::string device;
  bool validate = false;  // Khronos validation with synchronization validation
  // Receives every validation message (warning or error). Default: print to stderr.
  std::function<void(const std::string&)> on_validation_message;
};

struct RenderStats {
  int slices = 0;
  double sample_distance_world = 0.0;
  double gpu_ms = 0.0;    // from timestamps, when the device supports them
  double host_ms = 0.0;   // record + submit + wait + readback
  std::uint64_t device_bytes = 0;
  // With EngineTuning::pass_timing: GPU time summed over the eye passes and over the light
  // passes; the rest of gpu_ms (clears, barriers, readback) is "other".
  double gpu_eye_ms = 0.0, gpu_light_ms = 0.0;
  // Fragments shaded, estimated from the projected slice area (eye and light passes together).
  double fragments = 0.0;
  // Tight proxy geometry: the fraction of the volume's box that slices were clipped to (1: none).
  double drawn_box_fraction = 1.0;
  // The render plan as applied: the technique that recorded (translucency may run as
  // half-angle) and the light passes it recorded.
  Technique technique = Technique::ViewAligned;
  int light_passes = 0;
  // The frame submitted the previous frame's command buffer again (EngineTuning::replay).
  bool replayed = false;
};

// Switches for measuring the engine's optimisations against their absence (`vkvol bench`).
struct EngineTuning {
  bool tight_bounds = true;  // clip slices to the bounds of data the transfer function makes visible
  // ... and each slice further to the convex hull of the visible 16³ bricks it cuts (needs tight_bounds)
  bool brick_skipping = true;
  bool pass_timing = false;  // timestamps around every pass; costs a device wait per pass
  bool prune = true;         // drop the terms, passes and buffers the scene cannot use (RenderPlan)
  // Submit the previous frame's command buffer again when nothing it was recorded from changed.
  bool replay = true;
  // Stop pixels whose alpha reached RenderSettings::termination_opacity (front-to-back eye passes)
  // where the plan predicts the saving outweighs the saturation passes (RenderPlan's term says).
  bool early_termination = true;
  // ... wherever it can run, skipping the prediction (tests of the terminated image)
  bool force_early_termination = false;

  bool operator==(const EngineTuning&) const = default;
};

// What a render will do, derived from the scene before recording (`Engine::plan`, `--explain`).
// With EngineTuning::prune the engine drops every term that is exactly zero for the scene: the
// image is the full model's to within float rounding.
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
  bool pruned = true;                            // EngineTuning::prune
  bool surface_shading = false;  // translucent: the gradient volume and the S term
  bool indirect_light = false;   // translucent: chromatic/blurred indirect light, two light buffers
  bool light_passes = false;     // lit techniques: a light pass after every eye pass but the last
  bool early_termination = false;  // eye passes front to back, saturated pixels stencilled out
  int eye_passes_per_slice = 1, light_passes_per_slice = 0;
  int slices = 0;                // planned across the volume's box
  int slices_drawn = 0;          // of those, the ones that meet the tight box (drawn)
  double drawn_box_fraction = 1.0;
  int eye_draws = 0, light_draws = 0;  // passes recorded over the frame
  std::vector<PlanTerm> terms;
  std::vector<PlanBuffer> buffers;
  std::uint64_t device_bytes = 0;  // sum of `buffers`
};

// Reduced fragment shaders over the view-aligned slices, for the device's throughput ceiling.
enum class ProbeShader {
  Trivial,      // a constant colour: rasterization and blending only
  VolumeFetch,  // one trilinear volume fetch, no transfer table or light lookup
};

class Engine {
 public:
  static Result<Engine> create(const EngineOptions& options = {});
  // Every Vulkan device the loader sees, with the index `EngineOptions::device` accepts.
  static Result<std::vector<DeviceInfo>> list_devices();

  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;
  ~Engine();

  const DeviceInfo& device() const;
  // Validation messages seen so far (0 unless validation is on).
  std::uint64_t validation_message_count() const;

  // Uploads a volume as a 3D texture of its own type; replaces the previous one. Fails with
  // DeviceLimit when it exceeds the 3D image limit or memory.
  Result<void> set_volume(const Volume& volume);
  // Renders the current volume. The image is linear premultiplied RGBA composited over the
  // background. `lights` is used by the lit techniques (half-angle needs exactly one) and
  // ignored by the emission–absorption ones.
  Result<Image> render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                       const RenderSettings& settings, RenderStats* stats = nullptr);
  Result<Image> render(const TransferFunction& tf, const Camera& camera, const RenderSettings& settings,
                       RenderStats* stats = nullptr) {
    return render(tf, camera, {}, settings, stats);
  }

  // The plan `render` with the same arguments follows (the current volume and tuning).
  Result<RenderPlan> plan(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                          const RenderSettings& settings);

  void set_tuning(const EngineTuning& tuning);
  const EngineTuning& tuning() const;

  // Draws the view-aligned slices `settings` asks for (whole box, no tight bounds) with a reduced
  // shader into the eye buffer and reports their time and fragments; the image is discarded.
  // Diagnostics: the translucency light buffer after the last light pass of the last translucent
  // render, as (indirect transmittance r, g, b, direct transmittance).
  Result<Image> read_light_buffer();

  Result<RenderStats> render_probe(ProbeShader shader, const Camera& camera, const RenderSettings& settings);

  struct Impl;

 private:
  explicit Engine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkvol
