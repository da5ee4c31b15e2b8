#include "vkvol/engine.h"

#include <chrono>
#include <optional>

#include "render/eye_target.h"
#include "render/transfer_texture.h"
#include "render/view_aligned.h"
#include "render/volume_texture.h"
#include "slicing/view_slices.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace vkvol {

// Members are destroyed in reverse order: the context, declared first, outlives every resource.
struct Engine::Impl {
  std::unique_ptr<vk::Context> ctx;
  vk::Commands commands;
  std::optional<render::VolumeTexture> volume;
  render::TransferTexture table;
  render::EyeTarget target;
  std::optional<render::ViewAligned> view_aligned;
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
  VKVOL_ASSIGN(auto texture, render::VolumeTexture::upload(*impl_->ctx, impl_->commands, volume));
  impl_->volume.emplace(std::move(texture));
  return {};
}

Result<Image> Engine::render(const TransferFunction& tf, const Camera& camera, const RenderSettings& settings,
                             RenderStats* stats) {
  const auto host_start = std::chrono::steady_clock::now();
  VKVOL_TRY(settings.validate());
  VKVOL_TRY(tf.validate());
  if (!impl_->volume) return make_error(ErrorCode::InvalidArgument, "Engine::render called before set_volume");
  vk::Context& ctx = *impl_->ctx;
  render::VolumeTexture& volume = *impl_->volume;

  const TransferTable table = tf.bake(volume.value_min(), volume.value_max());
  VKVOL_TRY(impl_->table.update(ctx, impl_->commands, table));

  const Box box = volume.bounds();
  const CameraMatrices m = camera_matrices(camera, box, double(settings.width) / double(settings.height));
  const slicing::SlicePlan plan =
      slicing::plan_view_slices(box, camera, m.clip, settings.slices, settings.sample_distance_world);
  const std::vector<glm::vec3> triangles = slicing::triangulate_slices(box, plan);

  gpu::SliceParams params{};
  params.view_proj = glm::mat4(m.view_proj);
  params.eye_perspective = glm::vec4(glm::vec3(camera.position), camera.projection == Projection::Perspective ? 1 : 0);
  params.axis_spacing = glm::vec4(glm::vec3(plan.axis), float(plan.spacing_world));
  params.world_to_texel_scale = glm::vec4(glm::vec3(volume.world_to_texel_scale()), 0.0f);
  params.world_to_texel_offset = glm::vec4(glm::vec3(volume.world_to_texel_offset()), 0.0f);
  // sampled texel → data value → table coordinate, folded into one affine map in double.
  const glm::dvec2 to_table = render::TransferTexture::value_to_texcoord(table);
  params.table_map = glm::vec4(float(volume.sample_scale() * to_table.x),
                               float(volume.sample_bias() * to_table.x + to_table.y), 0.0f, 0.0f);

  const glm::dvec4 bg = settings.background;
  const glm::vec4 clear(glm::dvec3(bg) * bg.a, bg.a);

  VKVOL_TRY(impl_->target.ensure(ctx, settings.width, settings.height, render::eye_format(settings.precision)));
  if (!impl_->view_aligned) {
    VKVOL_ASSIGN(auto technique, render::ViewAligned::create(ctx));
    impl_->view_aligned.emplace(std::move(technique));
  }

  VKVOL_ASSIGN(VkCommandBuffer cmd, impl_->commands.begin());
  impl_->commands.write_start_timestamp();
  VKVOL_TRY(impl_->view_aligned->record(ctx, cmd, impl_->target, volume, impl_->table, params, triangles, clear));
  impl_->target.record_readback(cmd);
  impl_->commands.write_end_timestamp();
  VKVOL_TRY(impl_->commands.submit_and_wait());
  VKVOL_ASSIGN(Image image, impl_->target.read(ctx));

  if (stats) {
    stats->slices = static_cast<int>(plan.depths.size());
    stats->sample_distance_world = plan.spacing_world;
    stats->gpu_ms = impl_->commands.gpu_ms();
    stats->host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - host_start).count();
    stats->device_bytes = ctx.allocated_bytes();
  }
  return image;
}

}  // namespace vkvol
