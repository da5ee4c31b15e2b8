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

#include "vkvol/bricks.h"
#include "vkvol/camera.h"
#include "vkvol/device.h"
#include "vkvol/image.h"
#include "vkvol/light.h"
#include "vkvol/render_plan.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"
#include "vkvol/volume_view.h"

namespace vkvol {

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

class RenderTask;
struct VulkanDevice;  // vkvol/vulkan_interop.h
struct VulkanImageTarget;

struct AsyncRenderOptions {
  // Command buffers the frame is split into, between slices (1..256): the steps of progress and
  // how soon a cancel takes effect. Axis-aligned frames are always one chunk.
  int chunks = 16;
  // Called on the render's own thread after each chunk the device finished, with the fraction
  // done (0..1]; keep it short, the next chunk waits for it.
  std::function<void(double progress)> on_progress;
};

// Threading and lifetimes:
// - Every method may be called from any thread. Calls on one Engine are serialised by a lock it
//   holds (a second caller waits for the first), so sharing one Engine between threads is safe
//   but renders one frame at a time; separate Engines on separate threads render concurrently.
// - EngineOptions::on_validation_message runs on the thread whose call produced the message.
// - The arguments of a call are read during the call only: nothing (volume memory, transfer
//   function, lights, pixel buffer) is referenced after it returns.
// - A moved-from Engine is empty: its methods return an InvalidArgument error, device() is an
//   empty DeviceInfo. Moving or destroying an Engine while another thread is inside one of its
//   methods is undefined, as for any object.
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

  // Uploads a volume (a Volume, or a VolumeView of the application's memory, read during this call
  // only and never copied whole on the host) as a 3D texture of its type's format
  // (vkvol/volume_view.h); replaces the previous one. Fails with InvalidArgument for an invalid
  // view and DeviceLimit when it exceeds the 3D image limit or memory. Strong guarantee: a
  // volume refused before upload (invalid, over the image limit) keeps the current one rendering.
  Result<void> set_volume(const VolumeView& volume);
  // Renders the current volume. The image is linear premultiplied RGBA composited over the
  // background. `lights` is used by the lit techniques (half-angle needs exactly one) and
  // ignored by the emission–absorption ones.
  Result<Image> render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                       const RenderSettings& settings, RenderStats* stats = nullptr);
  Result<Image> render(const TransferFunction& tf, const Camera& camera, const RenderSettings& settings,
                       RenderStats* stats = nullptr) {
    return render(tf, camera, {}, settings, stats);
  }
  // The same image written into the application's memory (float RGBA or 8-bit sRGB, its own row
  // stride; vkvol/image.h), with no image allocated per frame. The buffer must be the settings'
  // width x height. On an error nothing is written.
  Result<void> render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                      const RenderSettings& settings, const PixelBuffer& out, RenderStats* stats = nullptr);

  // A brick of a larger volume (vkvol/bricks.h): the current volume holds the brick's stored
  // voxels; the frame is planned for `brick.whole` and keeps the brick's samples. The image is
  // premultiplied RGBA over transparent black (no background), for compositing. View-aligned,
  // half-angle (lit from the light history: BrickFrame::light_from_history) and translucent (its
  // light passes from the bricks' light samples on the device); lit ones need 32f. No replay,
  // early termination or tight bounds (each would differ per brick).
  Result<Image> render_brick(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                             const RenderSettings& settings, const BrickFrame& brick, RenderStats* stats = nullptr);
  // Half-angle: the brick's light passes alone (every slice's), returning the light leaving the
  // brick, brick.light_in (or 1) times its transmittance (with light_in empty: the brick's own
  // transmittance map). With `history`, the brick's light history too (vkvol/bricks.h; 32f).
  Result<LightMap> brick_light(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                               const RenderSettings& settings, const BrickFrame& brick,
                               LightHistory* history = nullptr, RenderStats* stats = nullptr);
  // The light history eye frames of bricks read (BrickFrame::light_from_history), kept on the
  // device until replaced.
  Result<void> set_light_history(const LightHistory& history);
  // Translucency: writes the brick's light samples into those kept on the device (zeros when
  // there are none of this frame's size; vkvol/bricks.h), drawing nothing else; with `samples`,
  // reads them all back after. 32f.
  Result<void> brick_light_samples(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                                   const RenderSettings& settings, const BrickFrame& brick,
                                   LightSamples* samples = nullptr, RenderStats* stats = nullptr);
  // Replaces the light samples kept on the device (the ranks' sum, vkvol/distributed.h), or
  // drops them, so the next brick_light_samples starts from zeros.
  Result<void> set_light_samples(const LightSamples& samples);
  void clear_light_samples();

  // The same render on a thread of its own, returned at once: progress by chunk, cancel, wait.
  // The arguments are copied. The Engine must outlive the task (or its wait()); calls on the
  // Engine made meanwhile wait for the render, as calls from two threads do.
  Result<RenderTask> render_async(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                                  const RenderSettings& settings, AsyncRenderOptions options = {});

  // The plan `render` with the same arguments follows (the current volume and tuning).
  Result<RenderPlan> plan(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                          const RenderSettings& settings);

  struct Impl;

 private:
  explicit Engine(std::unique_ptr<Impl> impl);
  // vkvol/diagnostics.h reaches inside.
  friend Impl& engine_impl(Engine& engine);
  friend Result<Engine> create_engine(const VulkanDevice& shared);
  friend Result<void> render_to_image(Engine& engine, const TransferFunction& tf, const Camera& camera,
                                      std::span<const Light> lights, const RenderSettings& settings,
                                      const VulkanImageTarget& target, RenderStats* stats);
  std::unique_ptr<Impl> impl_;
};

// A render running on a thread of its own (Engine::render_async). progress(), done() and cancel()
// may be called from any thread at any time; wait() (and stats()) from one thread at a time.
class RenderTask {
 public:
  RenderTask() = default;  // empty: wait() returns an error
  RenderTask(RenderTask&&) noexcept;
  RenderTask& operator=(RenderTask&&) noexcept;
  ~RenderTask();  // cancels a render still running and waits for it to stop

  // The fraction of the frame the device has finished, by chunk: 0 to 1.
  double progress() const;
  bool done() const;
  // Asks the render to stop after the chunk the device is running: wait() then returns a
  // Cancelled error (or the image, if it had already finished). The engine stays usable and its
  // next frame is rendered afresh.
  void cancel();
  // Blocks until the render ends; the image, or the error that stopped it. Once: later calls
  // return an InvalidArgument error.
  Result<Image> wait();
  // What the render measured (RenderStats), once wait() returned its image.
  RenderStats stats() const;

  struct State;

 private:
  explicit RenderTask(std::shared_ptr<State> state) : state_(std::move(state)) {}
  friend class Engine;
  std::shared_ptr<State> state_;
};

}  // namespace vkvol
