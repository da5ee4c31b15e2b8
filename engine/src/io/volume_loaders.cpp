#include "vkvol/volume_io.h"
namespace vkvol {
Result<Volume> load_volume(const std::string&, const LoadOptions&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
}  // namespace vkvol
