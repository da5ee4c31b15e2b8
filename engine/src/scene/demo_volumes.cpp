#include "vkvol/volume_io.h"
namespace vkvol {
Result<Volume> make_demo_volume(std::string_view) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
bool is_demo_source(std::string_view s) { return s.rfind("demo:", 0) == 0; }
}  // namespace vkvol
