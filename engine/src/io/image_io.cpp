#include "vkvol/image.h"
namespace vkvol {
Result<void> write_image(const std::string&, const Image&, ExrPixelType) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<Image> read_exr(const std::string&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
}  // namespace vkvol
