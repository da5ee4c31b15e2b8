#include "vkvol/scene.h"
namespace vkvol {
Camera CameraSpec::resolve(const Box&, double) const { return {}; }
Result<Scene> parse_scene_json(std::string_view, std::string_view, const std::string&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<Scene> load_scene_file(const std::string&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
}  // namespace vkvol
