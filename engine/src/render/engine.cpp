#include "vkvol/engine.h"

#include <chrono>
#include <optional>

#include "render/axis_aligned.h"
#include "render/eye_target.h"
#include "render/frame.h"
#include "render/half_angle.h"
#include "render/transfer_texture.h"
#include "render/view_aligned.h"
#include "render/volume_texture.h"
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

  Result<void> record(render::Frame& frame);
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
  return Engine(std::move(impl));
}

Result<std::vector<DeviceInfo>> Engine::list_devices() { return vk::Context::enumerate_devices(); }

const DeviceInfo& Engine::device() const { return impl_->ctx->info(); }

std::uint64_t Engine::validation_message_count() const { return impl_->ctx->validation_message_count(); }

Result<void> Engine::set_volume(const Volume& volume) {
  impl_->volume.reset();  // free the old texture first: two large volumes may not fit together
  if (impl_->axis_aligned) impl_->axis_aligned->release_stacks();  // rebuilt from the new volume
  VKVOL_ASSIGN(auto texture, render::VolumeTexture::upload(*impl_->ctx, impl_->commands, volume));
  impl_->volume.emplace(std::move(texture));
  return {};
}

template <class Technique>
Result<Technique*> lazily(vk::Context& ctx, std::optional<Technique>& slot) {
  if (!slot) {
    VKVOL_ASSIGN(auto created, Technique::create(ctx));
    slot.emplace(std::move(created));
  }
  return &*slot;
}

Result<void> Engine::Impl::record(render::Frame& frame) {
  switch (frame.settings.technique) {
    case Technique::ViewAligned: {
      VKVOL_ASSIGN(auto* technique, lazily(*ctx, view_aligned));
      return technique->record(frame);
    }
    case Technique::HalfAngle: {
      VKVOL_ASSIGN(auto* technique, lazily(*ctx, half_angle));
      return technique->record(frame);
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
  VKVOL_TRY(settings.validate());
  VKVOL_TRY(tf.validate());
  if (!impl_->volume) return make_error(ErrorCode::InvalidArgument, "Engine::render called before set_volume");
  vk::Context& ctx = *impl_->ctx;
  render::VolumeTexture& volume = *impl_->volume;

  const TransferTable table = tf.bake(volume.value_min(), volume.value_max());
  VKVOL_TRY(impl_->table.update(ctx, impl_->commands, table));
  const CameraMatrices matrices =
      camera_matrices(camera, volume.bounds(), double(settings.width) / double(settings.height));
  VKVOL_TRY(impl_->eye.ensure(ctx, settings.width, settings.height, render::eye_format(settings.precision)));

  VKVOL_ASSIGN(VkCommandBuffer cmd, impl_->commands.begin());
  render::Frame frame{ctx, cmd, impl_->eye, volume, impl_->table, table, camera, matrices, settings, lights};
  impl_->commands.write_start_timestamp();
  VKVOL_TRY(impl_->record(frame));
  impl_->eye.record_readback(cmd);
  impl_->commands.write_end_timestamp();
  VKVOL_TRY(impl_->commands.submit_and_wait());
  VKVOL_ASSIGN(Image image, impl_->eye.read(ctx, settings.background));

  if (stats) {
    stats->slices = frame.slices_drawn;
    stats->sample_distance_world = frame.slice_spacing_world;
    stats->gpu_ms = impl_->commands.gpu_ms();
    stats->host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - host_start).count();
    stats->device_bytes = ctx.allocated_bytes();
  }
  return image;
}

}  // namespace vkvol
