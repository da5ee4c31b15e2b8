#include "vkvol/engine.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "render/axis_aligned.h"
#include "render/eye_target.h"
#include "render/frame.h"
#include "render/gpu_timer.h"
#include "render/gradient_volume.h"
#include "render/half_angle.h"
#include "render/render_plan.h"
#include "render/throughput_probe.h"
#include "render/transfer_texture.h"
#include "render/translucent.h"
#include "render/view_aligned.h"
#include "render/volume_texture.h"
#include "scene/frame_validation.h"
#include "slicing/data_bounds.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace vkvol {

// Members are destroyed in reverse order: the context, declared first, outlives every resource.
struct Engine::Impl {
  std::unique_ptr<vk::Context> ctx;
  vk::Commands commands;
  std::optional<render::VolumeTexture> volume;
  render::TransferTexture table;
  render::EyeTarget eye;
  // Techniques are created on first use, so a scene pays only for the pipelines it needs.
  std::optional<render::ViewAligned> view_aligned;
  std::optional<render::AxisAligned> axis_aligned;
  std::optional<render::HalfAngle> half_angle;
  std::optional<render::Translucent> translucent;
  // Translucency's inputs, made only when a scene needs them: the indirect extinction table, and
  // the gradient volume (surface shading), computed once per volume.
  render::TransferTexture indirect_table;
  std::optional<render::GradientVolume> gradient;
  std::optional<render::ThroughputProbe> probe;

  EngineTuning tuning;
  std::optional<render::PassTimer> timer;  // created when pass timing is first asked for
  slicing::BrickRanges bricks;             // of the current volume, for tight proxy geometry
  render::CoarseVolume coarse;             // of the current volume, for the termination estimate
  std::vector<glm::vec4> bounds_table;     // the table `bounds` was computed for
  slicing::DataBounds bounds;

  Result<void> record(render::Frame& frame, const RenderPlan& plan);
  // Uploads and computes what the technique reads before the frame's recording starts.
  Result<void> prepare(const TransferTable& table, const RenderPlan& plan);
  Result<RenderPlan> make_plan(const TransferFunction& tf, const TransferTable& table, const Camera& camera,
                               const CameraMatrices& matrices, std::span<const Light> lights,
                               const RenderSettings& settings);
  // Where slices are drawn: the visible data's bounds and hull bricks, recomputed when the table
  // changes (the bricks point into `bounds`).
  slicing::SliceRegion draw_region(const TransferTable& baked);
  Result<render::PassTimer*> pass_timer();

  // Command-buffer replay (EngineTuning::replay): what the last frame was recorded from, and what
  // its technique reported. Anything else that records into the images a frame uses (a new
  // volume, the probe, a light-buffer readback) forgets it.
  struct FrameInputs {
    TransferFunction tf;
    Camera camera;
    std::vector<Light> lights;
    RenderSettings settings;
    EngineTuning tuning;
    bool operator==(const FrameInputs&) const = default;
  };
  struct FrameResults {
    int slices_drawn = 0;
    double slice_spacing_world = 0.0;
    double fragments = 0.0;
    int light_passes_drawn = 0;
    Box draw_box;
    Technique technique = Technique::ViewAligned;
  };
  struct Recording {
    std::optional<FrameInputs> inputs;
    int times = 0;    // consecutive recordings from equal inputs
    int replays = 0;  // submissions since the last recording
    FrameResults results;
  };
  vk::Commands frame_commands;  // the frame's own buffer: uploads use `commands`
  Recording recording;
  Result<void> record_frame(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                            const RenderSettings& settings, render::PassTimer* pass_timer);
};

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;
Engine::~Engine() = default;

Result<Engine> Engine::create(const EngineOptions& options) {
  auto impl = std::make_unique<Impl>();
  vk::ContextOptions co;
  co.device = options.device;
  co.validate = options.validate;
  co.on_validation_message = options.on_validation_message;
  VKVOL_ASSIGN(impl->ctx, vk::Context::create(co));
  VKVOL_ASSIGN(impl->commands, vk::Commands::create(*impl->ctx));
  VKVOL_ASSIGN(impl->frame_commands, vk::Commands::create(*impl->ctx));
  return Engine(std::move(impl));
}

Result<std::vector<DeviceInfo>> Engine::list_devices() { return vk::Context::enumerate_devices(); }

const DeviceInfo& Engine::device() const { return impl_->ctx->info(); }

std::uint64_t Engine::validation_message_count() const { return impl_->ctx->validation_message_count(); }

Result<void> Engine::set_volume(const Volume& volume) {
  impl_->recording = {};
  impl_->volume.reset();  // free the old textures first: two large volumes may not fit together
  impl_->gradient.reset();
  if (impl_->axis_aligned) impl_->axis_aligned->release_stacks();  // rebuilt from the new volume
  VKVOL_ASSIGN(auto texture, render::VolumeTexture::upload(*impl_->ctx, impl_->commands, volume));
  impl_->volume.emplace(std::move(texture));
  impl_->bricks = slicing::compute_brick_ranges(volume);
  impl_->coarse = render::CoarseVolume::average(volume);
  impl_->bounds_table.clear();
  return {};
}

Result<RenderPlan> Engine::plan(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                               const RenderSettings& settings) {
  if (!impl_->volume) return make_error(ErrorCode::InvalidArgument, "Engine::plan called before set_volume");
  VKVOL_TRY(validate_frame(impl_->volume->bounds(), tf, camera, lights, settings));
  const TransferTable table = tf.bake(impl_->volume->value_min(), impl_->volume->value_max());
  const CameraMatrices matrices =
      camera_matrices(camera, impl_->volume->bounds(), double(settings.width) / double(settings.height));
  return impl_->make_plan(tf, table, camera, matrices, lights, settings);
}

void Engine::set_tuning(const EngineTuning& tuning) { impl_->tuning = tuning; }
const EngineTuning& Engine::tuning() const { return impl_->tuning; }

slicing::SliceRegion Engine::Impl::draw_region(const TransferTable& baked) {
  if (!tuning.tight_bounds || bricks.empty()) return volume->bounds();
  if (bounds_table.empty() || baked.entries != bounds_table) {
    bounds = slicing::tight_data_bounds(bricks, baked);
    bounds_table = baked.entries;
  }
  if (!tuning.brick_skipping || !bounds.has_data) return bounds.box;
  return {bounds.box, bounds.hull_bricks, bounds.brick_size_world};
}

Result<RenderPlan> Engine::Impl::make_plan(const TransferFunction& tf, const TransferTable& baked, const Camera& camera,
                                           const CameraMatrices& matrices, std::span<const Light> lights,
                                           const RenderSettings& settings) {
  const slicing::SliceRegion region = draw_region(baked);
  VKVOL_ASSIGN(RenderPlan plan, render::derive_plan({tf, baked, lights, settings, camera, matrices, *volume, region,
                                                     tuning.prune, tuning.early_termination,
                                                     render::termination_mask_format(*ctx), &coarse,
                                                     tuning.force_early_termination}));
  // The volume keeps the precision it was stored in: 8/16-bit integers as 8/16-bit unorm, floats
  // as 32-bit float. Narrowing floats is not exact in general, and on lavapipe unorm fetches are
  // slower than float ones (docs/PERFORMANCE.md), so no conversion would pay there.
  const VkFormat vf = volume->image().format();
  plan.terms.push_back({"volume texture", true,
                        vf == VK_FORMAT_R8_UNORM    ? "8-bit voxels as stored: R8_UNORM"
                        : vf == VK_FORMAT_R16_UNORM ? "16-bit voxels as stored: R16_UNORM (int16 offset by 32768)"
                                                    : "float voxels as stored: R32_SFLOAT"});
  // Empty-space skipping happens in the geometry, so it is reported here rather than as a term of
  // the technique.
  const std::string bricks_seen = std::to_string(bounds.visible_bricks) + " of " + std::to_string(bounds.total_bricks) +
                                  " bricks of 16³ visible";
  plan.terms.push_back({"tight box", tuning.tight_bounds && !bricks.empty(),
                        !tuning.tight_bounds ? "tight bounds off" : "slices clipped to the visible bricks' box: " + bricks_seen});
  plan.terms.push_back({"brick skipping", !region.bricks.empty(),
                        !tuning.tight_bounds || !tuning.brick_skipping
                            ? "brick skipping off"
                            : region.bricks.empty() ? "nothing visible to narrow to"
                                                    : "each slice cut to the hull of the " +
                                                          std::to_string(region.bricks.size()) +
                                                          " surface bricks it crosses"});
  return plan;
}

Result<void> Engine::Impl::prepare(const TransferTable& baked, const RenderPlan& plan) {
  if (plan.technique != Technique::Translucent) return {};
  // Without transport colours the indirect light is attenuated like the direct light: τ_i = σ.
  std::vector<glm::vec4> indirect = baked.indirect;
  if (indirect.empty())
    for (const glm::vec4& e : baked.entries) indirect.emplace_back(e.a, e.a, e.a, 0.0f);
  VKVOL_TRY(indirect_table.update(*ctx, commands, indirect));
  if (plan.surface_shading && !gradient) {
    VKVOL_ASSIGN(auto computed, render::GradientVolume::compute(*ctx, commands, *volume));
    gradient.emplace(std::move(computed));
  }
  return {};
}

Result<Image> Engine::read_light_buffer() {
  if (!impl_->translucent) return make_error(ErrorCode::InvalidArgument, "read_light_buffer: no translucent render yet");
  impl_->recording = {};  // the readback moves the light buffer out of the state frames leave it in
  return impl_->translucent->read_light_buffer(*impl_->ctx, impl_->commands);
}

Result<render::PassTimer*> Engine::Impl::pass_timer() {
  if (!tuning.pass_timing || !ctx->timestamps_supported()) return nullptr;
  // Half-angle draws two passes per slice at most, plus the clears.
  if (!timer) {
    VKVOL_ASSIGN(auto created, render::PassTimer::create(*ctx, 2 * RenderSettings::kMaxSlices + 8));
    timer.emplace(std::move(created));
  }
  return &*timer;
}

template <class Technique>
Result<Technique*> lazily(vk::Context& ctx, std::optional<Technique>& slot) {
  if (!slot) {
    VKVOL_ASSIGN(auto created, Technique::create(ctx));
    slot.emplace(std::move(created));
  }
  return &*slot;
}

Result<void> Engine::Impl::record(render::Frame& frame, const RenderPlan& plan) {
  switch (frame.settings.technique) {
    case Technique::ViewAligned: {
      VKVOL_ASSIGN(auto* technique, lazily(*ctx, view_aligned));
      return technique->record(frame);
    }
    case Technique::HalfAngle: {
      VKVOL_ASSIGN(auto* technique, lazily(*ctx, half_angle));
      return technique->record(frame);
    }
    case Technique::Translucent: {
      VKVOL_ASSIGN(auto* technique, lazily(*ctx, translucent));
      return technique->record(frame, indirect_table, plan.surface_shading && gradient ? &*gradient : nullptr);
    }
    case Technique::AxisAligned: {
      VKVOL_ASSIGN(auto* technique, lazily(*ctx, axis_aligned));
      return technique->record(frame);
    }
  }
  return make_error(ErrorCode::Unsupported,
                    std::string("technique ") + to_string(frame.settings.technique) + " is not available yet");
}

Result<Image> Engine::render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                             const RenderSettings& settings, RenderStats* stats) {
  const auto host_start = std::chrono::steady_clock::now();
  if (!impl_->volume) return make_error(ErrorCode::InvalidArgument, "Engine::render called before set_volume");
  VKVOL_TRY(validate_frame(impl_->volume->bounds(), tf, camera, lights, settings));
  vk::Context& ctx = *impl_->ctx;
  render::VolumeTexture& volume = *impl_->volume;

  Impl::FrameInputs inputs{tf, camera, {lights.begin(), lights.end()}, settings, impl_->tuning};
  Impl::Recording& last = impl_->recording;
  VKVOL_ASSIGN(render::PassTimer* timer, impl_->pass_timer());
  if (impl_->tuning.replay && last.inputs && *last.inputs == inputs && last.times >= 2) {
    // Nothing the recording depends on changed, and the images start where the last frame left
    // them: submit the same commands again.
    VKVOL_TRY(impl_->frame_commands.submit_again_and_wait());
    ++last.replays;
  } else {
    // The first repeat records once more: its images start from the state the frame leaves them
    // in, so its commands (and not the first frame's) are the ones safe to replay.
    const int times = last.inputs && *last.inputs == inputs ? last.times + 1 : 1;
    VKVOL_TRY(impl_->record_frame(tf, camera, lights, settings, timer));
    last.times = times;
    last.inputs = std::move(inputs);
    last.replays = 0;
  }
  const Impl::FrameResults& frame = last.results;
  auto read = impl_->eye.read(ctx, settings.background);
  if (!read.ok() && read.error().code == ErrorCode::InvalidArgument && !lights.empty() &&
      (settings.technique == Technique::HalfAngle || settings.technique == Technique::Translucent)) {
    // Name the input most likely to blame: the light's radiance.
    const Light& l = lights[0];
    return make_error(ErrorCode::InvalidArgument, read.error().message + " (lights[0].intensity is " +
                                                      std::to_string(l.intensity) + ", its colour peaks at " +
                                                      std::to_string(std::max({l.color.r, l.color.g, l.color.b})) + ")");
  }
  VKVOL_ASSIGN(Image image, std::move(read));
  render::PassTimes passes;
  if (timer) {
    VKVOL_ASSIGN(passes, timer->resolve(ctx));
  }

  if (stats) {
    stats->slices = frame.slices_drawn;
    stats->sample_distance_world = frame.slice_spacing_world;
    stats->gpu_ms = impl_->frame_commands.gpu_ms();
    stats->host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - host_start).count();
    stats->device_bytes = ctx.allocated_bytes();
    stats->gpu_eye_ms = passes.eye_ms;
    stats->gpu_light_ms = passes.light_ms;
    stats->fragments = frame.fragments;
    stats->technique = frame.technique;
    stats->light_passes = frame.light_passes_drawn;
    stats->replayed = last.replays > 0;
    const glm::dvec3 full = volume.bounds().size(), drawn = glm::max(frame.draw_box.size(), glm::dvec3(0.0));
    const double full_volume = full.x * full.y * full.z;
    stats->drawn_box_fraction = full_volume > 0.0 ? drawn.x * drawn.y * drawn.z / full_volume : 1.0;
  }
  return image;
}

Result<void> Engine::Impl::record_frame(const TransferFunction& tf, const Camera& camera,
                                        std::span<const Light> lights, const RenderSettings& settings,
                                        render::PassTimer* pass_timer) {
  recording.inputs.reset();  // a failure below leaves nothing to replay
  const TransferTable baked = tf.bake(volume->value_min(), volume->value_max());
  VKVOL_TRY(table.update(*ctx, commands, baked));
  const CameraMatrices matrices =
      camera_matrices(camera, volume->bounds(), double(settings.width) / double(settings.height));
  VKVOL_TRY(eye.ensure(*ctx, settings.width, settings.height, render::eye_format(settings.precision)));

  VKVOL_ASSIGN(const RenderPlan plan, make_plan(tf, baked, camera, matrices, lights, settings));
  VKVOL_TRY(prepare(baked, plan));
  // The plan's technique records: translucency without its extra terms runs as half-angle.
  RenderSettings planned = settings;
  planned.technique = plan.technique;
  VKVOL_ASSIGN(VkCommandBuffer cmd, frame_commands.begin(vk::Commands::Use::Reusable));
  render::Frame frame{*ctx, cmd, eye, *volume, table, baked, &tf, camera, matrices, planned, lights};
  const slicing::SliceRegion region = draw_region(baked);
  frame.draw_box = region.box;
  frame.draw_bricks = region.bricks;
  frame.brick_size_world = region.brick_size;
  frame.light_passes = plan.light_passes;
  frame.early_termination = plan.early_termination;
  frame.timer = pass_timer;
  if (pass_timer) pass_timer->reset(cmd);
  frame_commands.write_start_timestamp();
  VKVOL_TRY(record(frame, plan));
  eye.record_readback(cmd);
  frame_commands.write_end_timestamp();
  VKVOL_TRY(frame_commands.submit_and_wait());
  recording.results = {frame.slices_drawn, frame.slice_spacing_world, frame.fragments, frame.light_passes_drawn,
                       frame.draw_box, plan.technique};
  return {};
}

Result<RenderStats> Engine::render_probe(ProbeShader shader, const Camera& camera, const RenderSettings& settings) {
  if (!impl_->volume) return make_error(ErrorCode::InvalidArgument, "Engine::render_probe called before set_volume");
  VKVOL_TRY(validate_frame(impl_->volume->bounds(), TransferFunction{}, camera, {}, settings));
  vk::Context& ctx = *impl_->ctx;
  render::VolumeTexture& volume = *impl_->volume;
  VKVOL_ASSIGN(auto* probe, lazily(ctx, impl_->probe));
  impl_->recording = {};  // the probe draws into the eye buffer
  const CameraMatrices matrices =
      camera_matrices(camera, volume.bounds(), double(settings.width) / double(settings.height));
  VKVOL_TRY(impl_->eye.ensure(ctx, settings.width, settings.height, render::eye_format(settings.precision)));
  const TransferTable no_table;  // the probe shaders read no table
  const auto host_start = std::chrono::steady_clock::now();
  VKVOL_ASSIGN(VkCommandBuffer cmd, impl_->commands.begin());
  render::Frame frame{ctx, cmd, impl_->eye, volume, impl_->table, no_table, nullptr, camera, matrices, settings, {}};
  frame.draw_box = volume.bounds();
  impl_->commands.write_start_timestamp();
  VKVOL_TRY(probe->record(frame, shader));
  impl_->commands.write_end_timestamp();
  VKVOL_TRY(impl_->commands.submit_and_wait());
  RenderStats stats;
  stats.slices = frame.slices_drawn;
  stats.sample_distance_world = frame.slice_spacing_world;
  stats.gpu_ms = impl_->commands.gpu_ms();
  stats.host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - host_start).count();
  stats.device_bytes = ctx.allocated_bytes();
  stats.fragments = frame.fragments;
  return stats;
}

}  // namespace vkvol
