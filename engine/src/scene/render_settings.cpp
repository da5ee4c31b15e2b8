#include "vkvol/render_settings.h"
namespace vkvol {
const char* to_string(Technique) { return "view-aligned"; }
const char* to_string(Precision) { return "16f"; }
Result<Technique> parse_technique(std::string_view) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<Precision> parse_precision(std::string_view) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<void> RenderSettings::validate() const { return {}; }
}  // namespace vkvol
