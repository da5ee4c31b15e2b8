// Engine: the public facade. Each frame is planned on the CPU (plan/), its derived resources
// prepared from the plan, then recorded by the plan's technique (render/) into one command buffer
// that is replayed while nothing it was recorded from changes.
#include "vkvol/engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "engine/frame_replay.h"
#include "engine/techniques.h"
#include "engine/volume_state.h"
#include "plan/frame_plan.h"
#include "render/eye_target.h"
#include "render/formats.h"
#include "render/image_output.h"
#include "render/frame.h"
#include "render/gpu_timer.h"
#include "render/transfer_texture.h"
#include "scene/frame_validation.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vkvol/diagnostics.h"
#include "vkvol/vulkan_interop.h"

namespace vkvol {

// Members are destroyed in reverse order: the context, declared first, outlives every resource.
struct Engine::Impl {
  // Held by every public call, so calls on one Engine from several threads run one at a time.
  std::mutex mutex;
  std::unique_ptr<vk::Context> ctx;
  vk::Commands commands;        // uploads and derived resources, submitted before a frame
  vk::Commands frame_commands;  // the frame's own buffer, kept for replay
  std::optional<VolumeState> volume;
  render::TransferTexture table;
  render::TransferTexture indirect_table;  // translucency: τ_i per entry
  render::PreintegratedTexture preintegrated;
  render::EyeTarget eye;
  Techniques techniques;
  EngineTuning tuning;
  std::optional<render::PassTimer> timer;  // created when pass timing is first asked for
  render::ImageOutput image_output;         // render_to_image
  FrameReplay replay;

  // A brick's frame (render_brick, brick_light): what it keeps, where its light starts, and what
  // it returns of the light.
  struct BrickPass {
    const BrickFrame& frame;
    bool light_only = false;
    LightMap* light_out = nullptr;
    LightHistory* history_out = nullptr;  // a light-only frame's light history
    LightSamples* samples_out = nullptr;  // translucency: the light samples after a light-only frame
  };
  // The volume a frame is planned for: the whole one for a brick, else the current one.
  plan::VolumeDesc frame_volume(const BrickPass* brick) const {
    if (!brick) return volume->desc();
    return {brick->frame.whole.bounds, brick->frame.whole.dims, volume->desc().format};
  }

  // The settings a frame records with: Precision::Auto made concrete for this device
  // (plan::choose_precision), and the size it renders at, the output's times the supersampling,
  // with the light buffer's default taken from the output's size.
  plan::PrecisionChoice resolve_settings(const RenderSettings& settings, std::span<const Light> world_lights,
                                         const BrickPass* brick = nullptr) const {
    const plan::VolumeDesc desc = frame_volume(brick);
    plan::PrecisionChoice chosen = plan::choose_precision(settings, ctx->info().type == "cpu", desc.bounds);
    RenderSettings& s = chosen.settings;
    if (s.supersample > 1) {
      if (is_lit(s.technique) && !world_lights.empty()) {
        const plan::LightBufferSize light = plan::light_buffer_size(s, desc, world_lights[0]);
        s.light_buffer_width = light.width, s.light_buffer_height = light.height;
        chosen.light_buffer_reason = light.why + " (of the output, before supersampling)";
      }
      s.width *= s.supersample, s.height *= s.supersample;
      s.supersample = 1;
    }
    return chosen;
  }
  // `chosen`: the settings from resolve_settings() and the reasons for what it chose.
  Result<plan::FramePlan> make_plan(const TransferFunction& tf, const TransferTable& baked, const Camera& camera,
                                    const CameraMatrices& matrices, std::span<const Light> lights,
                                    const plan::PrecisionChoice& chosen, const BrickPass* brick = nullptr);
  // Builds every derived resource the plan lists and the frame does not have yet.
  Result<void> prepare(const TransferTable& baked, const plan::FramePlan& plan);
  Result<render::PassTimer*> pass_timer();
  // A frame split into `chunks` command buffers, submitted one by one with `after_chunk` called
  // between them (render_async's progress and cancel).
  struct Chunking {
    std::size_t chunks = 1;
    vk::Commands::AfterChunk after_chunk;
  };
  // Renders one frame into the eye target and hands it to `read`, which copies it out.
  using EyeRead = std::function<Result<void>(const render::EyeTarget&)>;
  Result<void> render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                      const RenderSettings& settings, RenderStats* stats, const EyeRead& read,
                      const Chunking* chunking = nullptr, const BrickPass* brick = nullptr);
  // Plans, prepares, records and submits one frame; returns what it reports.
  Result<FrameReplay::Results> record_frame(const TransferFunction& tf, const Camera& camera,
                                            std::span<const Light> lights, const plan::PrecisionChoice& chosen,
                                            render::PassTimer* timer, const Chunking* chunking,
                                            const BrickPass* brick);
  // A brick's pre-integrated slabs sample half a path between slices beyond each sample: the
  // stored voxels around its box must hold that reach (ghost_voxels), else it is refused.
  Result<void> check_slab_reach(const plan::FramePlan& plan, const Camera& camera, const RenderSettings& s,
                                const Box& owned) {
    // The path between slices is longest on the rays furthest from the slice normal: the image's
    // corners under perspective, and for half-angle slicing up to 45° more (1/0.7).
    double cos_min = 1.0;
    if (camera.projection == Projection::Perspective) {
      const double t = std::tan(glm::radians(camera.fov_y_deg) / 2.0);
      const double aspect = double(s.width) / double(s.height);
      cos_min = 1.0 / std::sqrt(1.0 + t * t * (1.0 + aspect * aspect));
    }
    if (is_lit(plan.technique)) cos_min *= 0.7;
    const double reach = 0.5 * plan.slice_spacing_world / cos_min;
    const Box& stored = volume->texture().bounds();
    const glm::dvec3 voxel = glm::dvec3(1.0) / volume->texture().inverse_spacing();
    for (int a = 0; a < 3; ++a) {
      const double below = std::isinf(owned.min[a]) ? std::numeric_limits<double>::infinity() : owned.min[a] - stored.min[a];
      const double above = std::isinf(owned.max[a]) ? std::numeric_limits<double>::infinity() : stored.max[a] - owned.max[a] - voxel[a];
      if (reach > std::min(below, above))
        return make_error(ErrorCode::InvalidArgument,
                          "a brick's ghost voxels do not hold the pre-integrated slabs' reach (" +
                              std::to_string(reach) + " world units): more slices, more ghost voxels "
                              "(vkvol/bricks.h ghost_voxels) or pre-integration off");
    }
    return {};
  }
  // Submits the recorded (or replayed) frame whole, or chunk by chunk.
  Result<void> submit_frame(bool again, const Chunking* chunking);
};

Engine::Impl& engine_impl(Engine& engine) { return *engine.impl_; }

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

namespace {
Error moved_from(const char* what) {
  return make_error(ErrorCode::InvalidArgument, std::string("Engine::") + what + ": this Engine was moved from");
}
}  // namespace

Result<Engine> create_engine(const VulkanDevice& shared) {
  auto impl = std::make_unique<Engine::Impl>();
  VKVOL_ASSIGN(impl->ctx, vk::Context::adopt(shared.instance, shared.physical_device, shared.device, shared.queue,
                                             shared.queue_family));
  VKVOL_ASSIGN(impl->commands, vk::Commands::create(*impl->ctx));
  VKVOL_ASSIGN(impl->frame_commands, vk::Commands::create(*impl->ctx));
  return Engine(std::move(impl));
}

Result<void> render_to_image(Engine& engine, const TransferFunction& tf, const Camera& camera,
                             std::span<const Light> lights, const RenderSettings& settings,
                             const VulkanImageTarget& target, RenderStats* stats) {
  Engine::Impl* impl = engine.impl_.get();
  if (!impl) return moved_from("render_to_image");
  std::lock_guard lock(impl->mutex);
  // The target is checked before anything renders.
  if (settings.supersample > 1)
    return make_error(ErrorCode::InvalidArgument,
                      "render_to_image: supersampling averages on the host; render into an Image or a PixelBuffer");
  VKVOL_TRY(render::ImageOutput::check(*impl->ctx, settings.width, settings.height, target));
  return impl->render(tf, camera, lights, settings, stats, [&](const render::EyeTarget&) {
    return impl->image_output.write(*impl->ctx, impl->commands, impl->techniques.pipelines(), impl->eye,
                                    settings.background, target);
  });
}

Result<std::vector<DeviceInfo>> Engine::list_devices() { return vk::Context::enumerate_devices(); }

const DeviceInfo& Engine::device() const {
  static const DeviceInfo none{};
  return impl_ ? impl_->ctx->info() : none;
}

std::uint64_t Engine::validation_message_count() const { return impl_ ? impl_->ctx->validation_message_count() : 0; }

Result<void> Engine::set_volume(const VolumeView& volume) {
  if (!impl_) return moved_from("set_volume");
  std::lock_guard lock(impl_->mutex);
  // What can be checked without uploading comes first: a volume refused here keeps the current one.
  if (auto valid = volume.validate(); !valid.ok())
    return make_error(valid.error().code, "Engine::set_volume: " + valid.error().message);
  const glm::ivec3 d = volume.dims;
  const std::uint32_t limit = impl_->ctx->info().max_image_dimension_3d;
  if (std::uint32_t(std::max({d.x, d.y, d.z})) > limit)
    return make_error(ErrorCode::DeviceLimit, "Engine::set_volume: volume " + std::to_string(d.x) + "x" +
                                                  std::to_string(d.y) + "x" + std::to_string(d.z) +
                                                  " exceeds the device's 3D image limit of " + std::to_string(limit));
  impl_->replay.forget();
  impl_->volume.reset();  // free the old textures first: two large volumes may not fit together
  VKVOL_ASSIGN(auto state, VolumeState::upload(*impl_->ctx, impl_->commands, volume));
  impl_->volume.emplace(std::move(state));
  return {};
}

Result<plan::FramePlan> Engine::Impl::make_plan(const TransferFunction& tf, const TransferTable& baked,
                                                const Camera& camera, const CameraMatrices& matrices,
                                                std::span<const Light> lights,
                                                const plan::PrecisionChoice& chosen, const BrickPass* brick) {
  const VkFormat mask = render::termination_mask_format(*ctx);
  const std::optional<plan::TexelFormat> mask_format =
      mask == VK_FORMAT_UNDEFINED ? std::nullopt : render::texel_format(mask);
  if (brick) {
    // Every brick plans the whole volume's frame from the same inputs, so all draw the same
    // polygons: no tight bounds or brick skipping (they follow each brick's data), and no early
    // termination (a pixel saturated in one brick is not saturated in the image).
    const plan::VolumeDesc whole = frame_volume(brick);
    plan::PlanInputs in{tf, baked, lights, chosen.settings, camera, matrices, whole, whole.bounds, nullptr, false,
                        tuning.prune, false, mask_format, nullptr, false, chosen.reason, chosen.light_buffer_reason};
    in.brick = brick->frame.owned;
    in.light_only = brick->light_only;
    return plan::derive_plan(in);
  }
  const slicing::SliceRegion region = volume->draw_region(baked, tuning);
  return plan::derive_plan({tf, baked, lights, chosen.settings, camera, matrices, volume->desc(), region,
                            volume->bounds(tuning), tuning.brick_skipping, tuning.prune, tuning.early_termination,
                            mask_format, &volume->coarse(), tuning.force_early_termination, chosen.reason,
                            chosen.light_buffer_reason});
}

Result<RenderPlan> Engine::plan(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                               const RenderSettings& given) {
  if (!impl_) return moved_from("plan");
  std::lock_guard lock(impl_->mutex);
  if (!impl_->volume) return make_error(ErrorCode::InvalidArgument, "Engine::plan called before set_volume");
  VKVOL_TRY(validate_frame(impl_->volume->desc().bounds, tf, camera, lights, given));
  const std::vector<Light> world_lights = lights_in_world(lights, camera);
  const plan::PrecisionChoice chosen = impl_->resolve_settings(given, world_lights);
  const RenderSettings& settings = chosen.settings;
  render::VolumeTexture& texture = impl_->volume->texture();
  const TransferTable table = tf.bake(texture.value_min(), texture.value_max());
  const CameraMatrices matrices =
      camera_matrices(camera, texture.bounds(), double(settings.width) / double(settings.height));
  VKVOL_ASSIGN(plan::FramePlan plan, impl_->make_plan(tf, table, camera, matrices, world_lights, chosen));
  return plan.report;
}

Result<void> Engine::Impl::prepare(const TransferTable& baked, const plan::FramePlan& plan) {
  if (plan.resource(plan::Resource::IndirectTable)) {
    // (τ_i rgb, σ): the light pass needs both and fetches them once. Without transport colours
    // the indirect light is attenuated like the direct light: τ_i = σ.
    std::vector<glm::vec4> indirect(baked.entries.size());
    for (std::size_t i = 0; i < indirect.size(); ++i) {
      const float sigma = baked.entries[i].a;
      indirect[i] = baked.indirect.empty() ? glm::vec4(sigma) : glm::vec4(glm::vec3(baked.indirect[i]), sigma);
    }
    VKVOL_TRY(indirect_table.update(*ctx, commands, indirect));
  }
  if (plan.preintegrated) VKVOL_TRY(preintegrated.update(*ctx, commands, baked));
  else VKVOL_TRY(preintegrated.ensure_bindable(*ctx, commands));
  VKVOL_TRY(volume->prepare(*ctx, commands, plan));
  if (plan.termination) VKVOL_TRY(eye.ensure_termination_mask(*ctx));
  return {};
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

Result<Image> Engine::render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                             const RenderSettings& settings, RenderStats* stats) {
  if (!impl_) return moved_from("render");
  std::lock_guard lock(impl_->mutex);
  Image image;
  VKVOL_TRY(impl_->render(tf, camera, lights, settings, stats, [&](const render::EyeTarget& eye) -> Result<void> {
    VKVOL_ASSIGN(image, eye.read(*impl_->ctx, settings.background, settings.supersample));
    return {};
  }));
  return image;
}

Result<void> Engine::render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                            const RenderSettings& settings, const PixelBuffer& out, RenderStats* stats) {
  if (!impl_) return moved_from("render");
  VKVOL_TRY(out.validate());
  std::lock_guard lock(impl_->mutex);
  if (out.width != settings.width || out.height != settings.height)
    return make_error(ErrorCode::InvalidArgument, "Engine::render: the pixel buffer is " + std::to_string(out.width) +
                                                      "x" + std::to_string(out.height) + " but the settings ask for " +
                                                      std::to_string(settings.width) + "x" +
                                                      std::to_string(settings.height));
  return impl_->render(tf, camera, lights, settings, stats, [&](const render::EyeTarget& eye) {
    return eye.read(*impl_->ctx, settings.background, out, settings.supersample);
  });
}

Result<Image> Engine::render_brick(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                                   const RenderSettings& settings, const BrickFrame& brick, RenderStats* stats) {
  if (!impl_) return moved_from("render_brick");
  std::lock_guard lock(impl_->mutex);
  Image image;
  const Impl::BrickPass pass{brick, false, nullptr};
  // Transparent black under the brick: the background goes under the composited image once.
  VKVOL_TRY(impl_->render(
      tf, camera, lights, settings, stats,
      [&](const render::EyeTarget& eye) -> Result<void> {
        VKVOL_ASSIGN(image, eye.read(*impl_->ctx, glm::dvec4(0.0), settings.supersample));
        return {};
      },
      nullptr, &pass));
  return image;
}

Result<LightMap> Engine::brick_light(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                                     const RenderSettings& settings, const BrickFrame& brick, LightHistory* history,
                                     RenderStats* stats) {
  if (!impl_) return moved_from("brick_light");
  std::lock_guard lock(impl_->mutex);
  if (settings.technique != Technique::HalfAngle)
    return make_error(ErrorCode::InvalidArgument, "Engine::brick_light: a brick's light is half-angle slicing's");
  LightMap light;
  const Impl::BrickPass pass{brick, true, &light, history};
  VKVOL_TRY(impl_->render(
      tf, camera, lights, settings, stats, [](const render::EyeTarget&) -> Result<void> { return {}; }, nullptr,
      &pass));
  return light;
}

Result<void> Engine::set_light_history(const LightHistory& history) {
  if (!impl_) return moved_from("set_light_history");
  std::lock_guard lock(impl_->mutex);
  impl_->replay.forget();
  VKVOL_ASSIGN(render::HalfAngle * half_angle, impl_->techniques.half_angle(*impl_->ctx));
  return half_angle->set_history(*impl_->ctx, impl_->commands, history);
}

Result<void> Engine::brick_light_samples(const TransferFunction& tf, const Camera& camera,
                                         std::span<const Light> lights, const RenderSettings& settings,
                                         const BrickFrame& brick, LightSamples* samples, RenderStats* stats) {
  if (!impl_) return moved_from("brick_light_samples");
  std::lock_guard lock(impl_->mutex);
  if (settings.technique != Technique::Translucent)
    return make_error(ErrorCode::InvalidArgument, "Engine::brick_light_samples: light samples are translucency's");
  const Impl::BrickPass pass{brick, true, nullptr, nullptr, samples};
  return impl_->render(
      tf, camera, lights, settings, stats, [](const render::EyeTarget&) -> Result<void> { return {}; }, nullptr,
      &pass);
}

Result<void> Engine::set_light_samples(const LightSamples& samples) {
  if (!impl_) return moved_from("set_light_samples");
  std::lock_guard lock(impl_->mutex);
  impl_->replay.forget();
  VKVOL_ASSIGN(render::Translucent * translucent, impl_->techniques.translucent(*impl_->ctx));
  return translucent->set_samples(*impl_->ctx, impl_->commands, samples);
}

void Engine::clear_light_samples() {
  if (!impl_) return;
  std::lock_guard lock(impl_->mutex);
  if (render::Translucent* translucent = impl_->techniques.translucent()) translucent->clear_samples();
}

// ---- render_async ----------------------------------------------------------------------------

struct RenderTask::State {
  // The inputs, copied: the caller's may be gone before the render starts.
  TransferFunction tf;
  Camera camera;
  std::vector<Light> lights;
  RenderSettings settings;
  AsyncRenderOptions options;

  std::atomic<double> progress{0.0};
  std::atomic<bool> cancelled{false}, finished{false};
  std::optional<Result<Image>> result;  // written by the render thread before `finished`
  RenderStats stats;
  bool taken = false;
  std::thread thread;
};

Result<RenderTask> Engine::render_async(const TransferFunction& tf, const Camera& camera,
                                        std::span<const Light> lights, const RenderSettings& settings,
                                        AsyncRenderOptions options) {
  if (!impl_) return moved_from("render_async");
  if (options.chunks < 1 || options.chunks > 256)
    return make_error(ErrorCode::InvalidArgument,
                      "Engine::render_async: chunks must be in 1..256, got " + std::to_string(options.chunks));
  auto state = std::make_shared<RenderTask::State>();
  state->tf = tf;
  state->camera = camera;
  state->lights.assign(lights.begin(), lights.end());
  state->settings = settings;
  state->options = std::move(options);
  Impl* impl = impl_.get();
  // The thread holds the state, not the task: a task moved or destroyed early finds it intact.
  state->thread = std::thread([impl, s = state.get()] {
    Impl::Chunking chunking;
    chunking.chunks = std::size_t(s->options.chunks);
    chunking.after_chunk = [s](std::size_t done, std::size_t count) {
      const double p = double(done) / double(count);
      s->progress = p;
      if (s->options.on_progress) s->options.on_progress(p);
      return !s->cancelled.load();
    };
    Image image;
    Result<void> r = [&]() -> Result<void> {
      std::lock_guard lock(impl->mutex);
      if (s->cancelled) return make_error(ErrorCode::Cancelled, "the render was cancelled before it started");
      return impl->render(s->tf, s->camera, s->lights, s->settings, &s->stats, [&](const render::EyeTarget& eye) -> Result<void> {
        VKVOL_ASSIGN(image, eye.read(*impl->ctx, s->settings.background, s->settings.supersample));
        return {};
      }, &chunking);
    }();
    if (r.ok()) {
      s->progress = 1.0;
      s->result.emplace(std::move(image));
    } else {
      s->result.emplace(r.error());
    }
    s->finished = true;
  });
  return RenderTask(std::move(state));
}

RenderTask::RenderTask(RenderTask&&) noexcept = default;

RenderTask& RenderTask::operator=(RenderTask&& other) noexcept {
  if (this != &other) {
    if (state_) {
      cancel();
      if (state_->thread.joinable()) state_->thread.join();
    }
    state_ = std::move(other.state_);
  }
  return *this;
}

RenderTask::~RenderTask() {
  if (!state_) return;
  cancel();
  if (state_->thread.joinable()) state_->thread.join();
}

RenderStats RenderTask::stats() const { return state_ && state_->finished ? state_->stats : RenderStats{}; }

double RenderTask::progress() const { return state_ ? state_->progress.load() : 0.0; }
bool RenderTask::done() const { return state_ && state_->finished.load(); }
void RenderTask::cancel() {
  if (state_) state_->cancelled = true;
}

Result<Image> RenderTask::wait() {
  if (!state_) return make_error(ErrorCode::InvalidArgument, "RenderTask::wait: this task holds no render");
  if (state_->thread.joinable()) state_->thread.join();
  if (state_->taken) return make_error(ErrorCode::InvalidArgument, "RenderTask::wait: the result was already taken");
  state_->taken = true;
  return std::move(*state_->result);
}

Result<void> Engine::Impl::render(const TransferFunction& tf, const Camera& camera, std::span<const Light> lights,
                                  const RenderSettings& given, RenderStats* stats, const EyeRead& read,
                                  const Chunking* chunking, const BrickPass* brick) {
  const auto host_start = std::chrono::steady_clock::now();
  if (!volume) return make_error(ErrorCode::InvalidArgument, "Engine::render called before set_volume");
  VKVOL_TRY(validate_frame(frame_volume(brick).bounds, tf, camera, lights, given));
  const std::vector<Light> world_lights = lights_in_world(lights, camera);
  const plan::PrecisionChoice chosen = resolve_settings(given, world_lights, brick);
  const RenderSettings& settings = chosen.settings;

  FrameReplay::Inputs inputs{tf, camera, world_lights, settings, tuning};
  VKVOL_ASSIGN(render::PassTimer* frame_timer, pass_timer());
  // A recording in fewer chunks than asked for is recorded again, so progress has its steps.
  const bool chunks_suffice = !chunking || frame_commands.chunk_count() >= chunking->chunks;
  FrameReplay::Results brick_results;
  if (brick) {
    // A brick's frame depends on inputs replay does not compare (its box, its incoming light).
    replay.forget();
    VKVOL_ASSIGN(brick_results, record_frame(tf, camera, world_lights, chosen, frame_timer, chunking, brick));
  } else if (tuning.replay && chunks_suffice && replay.can_replay(inputs)) {
    // Nothing the recording depends on changed, and the images start where the last frame left
    // them: submit the same commands again.
    if (auto r = submit_frame(true, chunking); !r.ok()) {
      replay.forget();  // a cancelled frame leaves the images part way
      return r.error();
    }
    replay.replayed();
  } else {
    const bool same = replay.same_as_last(inputs);
    replay.recording();
    auto results = record_frame(tf, camera, world_lights, chosen, frame_timer, chunking, nullptr);
    if (!results.ok()) {
      replay.forget();
      return results.error();
    }
    replay.recorded(std::move(inputs), *results, same);
  }
  const FrameReplay::Results& frame = brick ? brick_results : replay.results();
  if (auto r = read(eye); !r.ok()) {
    if (r.error().code == ErrorCode::InvalidArgument && !world_lights.empty() && is_lit(settings.technique)) {
      // Name the input most likely to blame: the light's radiance.
      const Light& l = world_lights[0];
      return make_error(ErrorCode::InvalidArgument, r.error().message + " (lights[0].intensity is " +
                                                        std::to_string(l.intensity) + ", its colour peaks at " +
                                                        std::to_string(std::max({l.color.r, l.color.g, l.color.b})) +
                                                        ")");
    }
    return r.error();
  }
  render::PassTimes passes;
  if (frame_timer) {
    VKVOL_ASSIGN(passes, frame_timer->resolve(*ctx));
  }

  if (stats) {
    stats->slices = frame.slices;
    stats->sample_distance_world = frame.slice_spacing_world;
    stats->gpu_ms = frame_commands.gpu_ms();
    stats->host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - host_start).count();
    stats->device_bytes = ctx->allocated_bytes();
    stats->gpu_eye_ms = passes.eye_ms;
    stats->gpu_light_ms = passes.light_ms;
    stats->fragments = frame.fragments;
    stats->technique = frame.technique;
    stats->light_passes = frame.light_passes_drawn;
    stats->replayed = replay.replaying();
    const glm::dvec3 full = frame_volume(brick).bounds.size(), drawn = glm::max(frame.draw_box.size(), glm::dvec3(0.0));
    const double full_volume = full.x * full.y * full.z;
    stats->drawn_box_fraction = full_volume > 0.0 ? drawn.x * drawn.y * drawn.z / full_volume : 1.0;
  }
  return {};
}

Result<FrameReplay::Results> Engine::Impl::record_frame(const TransferFunction& tf, const Camera& camera,
                                                        std::span<const Light> lights,
                                                        const plan::PrecisionChoice& chosen,
                                                        render::PassTimer* pass_timer, const Chunking* chunking,
                                                        const BrickPass* brick) {
  const RenderSettings& settings = chosen.settings;
  render::VolumeTexture& texture = volume->texture();
  // A brick bakes the table over the whole volume's range and views the whole box, as every
  // other brick does.
  const TransferTable baked = brick ? tf.bake(brick->frame.whole.value_min, brick->frame.whole.value_max)
                                    : tf.bake(texture.value_min(), texture.value_max());
  VKVOL_TRY(table.update(*ctx, commands, baked));
  const CameraMatrices matrices = camera_matrices(camera, brick ? brick->frame.whole.bounds : texture.bounds(),
                                                  double(settings.width) / double(settings.height));
  VKVOL_TRY(eye.ensure(*ctx, settings.width, settings.height, render::eye_format(settings.precision)));
  VKVOL_ASSIGN(plan::FramePlan plan, make_plan(tf, baked, camera, matrices, lights, chosen, brick));
  const bool lit = plan.technique == Technique::HalfAngle || plan.technique == Technique::Translucent;
  if (brick && (brick->light_out || brick->frame.light_from_history) && plan.technique != Technique::HalfAngle)
    return make_error(ErrorCode::InvalidArgument, "a brick's light history is half-angle slicing's");
  if (brick && brick->samples_out && plan.technique != Technique::Translucent)
    return make_error(ErrorCode::InvalidArgument, "light samples are translucency's (this frame is planned as " +
                                                      std::string(to_string(plan.technique)) + ")");
  plan.record_history = brick && brick->history_out;
  // A translucent brick's light passes always read the bricks' light samples.
  plan.light_from_history = brick && (plan.technique == Technique::Translucent ? !brick->light_only
                                                                               : brick->frame.light_from_history);
  if (brick && lit && settings.precision != Precision::Float32)
    return make_error(ErrorCode::InvalidArgument,
                      "a brick's light (its history, or translucency's light samples) needs 32f precision");
  if (brick && plan.preintegrated) VKVOL_TRY(check_slab_reach(plan, camera, settings, brick->frame.owned));
  VKVOL_TRY(prepare(baked, plan));
  if (brick && !brick->frame.light_in.empty() && plan.technique == Technique::HalfAngle) {
    VKVOL_ASSIGN(render::HalfAngle * half_angle, techniques.half_angle(*ctx));
    VKVOL_TRY(half_angle->preload_light(*ctx, commands, *plan.resource(plan::Resource::LightBuffer),
                                        brick->frame.light_in));
  }
  // The plan's technique records: translucency without its extra terms runs as half-angle.
  RenderSettings planned = settings;
  planned.technique = plan.technique;
  VKVOL_ASSIGN(VkCommandBuffer cmd, frame_commands.begin(vk::Commands::Use::Reusable));
  render::Frame frame{*ctx, cmd, techniques.pipelines(), eye, texture, table, baked, &tf, camera, matrices, planned, lights};
  frame.indirect_table = &indirect_table;
  frame.preintegrated = &preintegrated;
  frame.gradient = volume->gradient();
  frame.stacks = volume->stacks();
  frame.timer = pass_timer;
  if (chunking) {
    frame.chunked = &frame_commands;
    frame.chunks = chunking->chunks;
  }
  if (pass_timer) pass_timer->reset(cmd);
  frame_commands.write_start_timestamp();
  VKVOL_TRY(techniques.record(*ctx, frame, plan));
  eye.record_readback(frame.cmd);
  frame_commands.write_end_timestamp();
  VKVOL_TRY(submit_frame(false, chunking));
  if (brick && plan.technique == Technique::HalfAngle) {
    VKVOL_ASSIGN(render::HalfAngle * half_angle, techniques.half_angle(*ctx));
    if (brick->light_out) {
      VKVOL_ASSIGN(brick->light_out->transmittance, half_angle->read_transmittance(*ctx, commands));
      brick->light_out->width = plan.light_view.width, brick->light_out->height = plan.light_view.height;
    }
    if (brick->history_out) {
      VKVOL_ASSIGN(*brick->history_out, half_angle->read_history(*ctx, commands));
    }
  } else if (brick && brick->samples_out) {
    VKVOL_ASSIGN(render::Translucent * translucent, techniques.translucent(*ctx));
    VKVOL_ASSIGN(*brick->samples_out, translucent->read_samples(*ctx, commands));
  }
  return FrameReplay::Results{plan.slices,   plan.slice_spacing_world, plan.fragments, frame.light_passes_drawn,
                              plan.draw_box, plan.technique};
}

Result<void> Engine::Impl::submit_frame(bool again, const Chunking* chunking) {
  if (!chunking) return again ? frame_commands.submit_again_and_wait() : frame_commands.submit_and_wait();
  return again ? frame_commands.submit_chunks_again_and_wait(chunking->after_chunk)
               : frame_commands.submit_chunks_and_wait(chunking->after_chunk);
}

// ---- vkvol/diagnostics.h ------------------------------------------------------------------------

void set_tuning(Engine& engine, const EngineTuning& tuning) {
  std::lock_guard lock(engine_impl(engine).mutex);
  engine_impl(engine).tuning = tuning;
}

const EngineTuning& tuning(const Engine& engine) { return engine_impl(const_cast<Engine&>(engine)).tuning; }

Result<Image> read_light_buffer(Engine& engine) {
  Engine::Impl& impl = engine_impl(engine);
  std::lock_guard lock(impl.mutex);
  render::Translucent* translucent = impl.techniques.translucent();
  if (!translucent) return make_error(ErrorCode::InvalidArgument, "read_light_buffer: no translucent render yet");
  impl.replay.forget();  // the readback moves the light buffer out of the state frames leave it in
  return translucent->read_light_buffer(*impl.ctx, impl.commands);
}

Result<RenderStats> render_probe(Engine& engine, ProbeShader shader, const Camera& camera,
                                 const RenderSettings& settings) {
  Engine::Impl& impl = engine_impl(engine);
  std::lock_guard lock(impl.mutex);
  if (!impl.volume) return make_error(ErrorCode::InvalidArgument, "render_probe called before set_volume");
  VKVOL_TRY(validate_frame(impl.volume->desc().bounds, TransferFunction{}, camera, {}, settings));
  vk::Context& ctx = *impl.ctx;
  impl.replay.forget();  // the probe draws into the eye buffer
  render::VolumeTexture& texture = impl.volume->texture();
  const CameraMatrices matrices =
      camera_matrices(camera, texture.bounds(), double(settings.width) / double(settings.height));
  // View-aligned slices over the whole box: no tight bounds, no termination, no table.
  RenderSettings probe = impl.resolve_settings(settings, {}).settings;
  probe.technique = Technique::ViewAligned;
  VKVOL_TRY(impl.eye.ensure(ctx, probe.width, probe.height, render::eye_format(probe.precision)));
  probe.preintegration = Preintegration::Off;
  const TransferFunction no_tf;
  const TransferTable no_table;
  VKVOL_ASSIGN(const plan::FramePlan plan,
               plan::derive_plan({no_tf, no_table, {}, probe, camera, matrices, impl.volume->desc(),
                                  impl.volume->desc().bounds, nullptr, false, true, false, std::nullopt, nullptr,
                                  false}));
  VKVOL_TRY(impl.preintegrated.ensure_bindable(ctx, impl.commands));
  const auto host_start = std::chrono::steady_clock::now();
  VKVOL_ASSIGN(VkCommandBuffer cmd, impl.commands.begin());
  render::Frame frame{ctx, cmd, impl.techniques.pipelines(), impl.eye, texture, impl.table, no_table, nullptr,
                      camera, matrices, probe, {}};
  // Every binding of the layout is written, the unused table's too (lavapipe reads each one).
  frame.preintegrated = &impl.preintegrated;
  impl.commands.write_start_timestamp();
  VKVOL_TRY(impl.techniques.record_probe(ctx, frame, plan, shader));
  impl.commands.write_end_timestamp();
  VKVOL_TRY(impl.commands.submit_and_wait());
  RenderStats stats;
  stats.slices = plan.slices;
  stats.sample_distance_world = plan.slice_spacing_world;
  stats.gpu_ms = impl.commands.gpu_ms();
  stats.host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - host_start).count();
  stats.device_bytes = ctx.allocated_bytes();
  stats.fragments = plan.fragments;
  return stats;
}

}  // namespace vkvol
