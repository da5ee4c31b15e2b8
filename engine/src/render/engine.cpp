#include "vkvol/engine.h"
namespace vkvol {
struct Engine::Impl { DeviceInfo info; };
Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;
Engine::~Engine() = default;
Result<Engine> Engine::create(const EngineOptions&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<std::vector<DeviceInfo>> Engine::list_devices() { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
const DeviceInfo& Engine::device() const { return impl_->info; }
std::uint64_t Engine::validation_message_count() const { return 0; }
Result<void> Engine::set_volume(const Volume&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<Image> Engine::render(const TransferFunction&, const Camera&, const RenderSettings&, RenderStats*) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
}  // namespace vkvol
