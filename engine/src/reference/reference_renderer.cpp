#include "vkvol/reference.h"
namespace vkvol {
Result<Image> render_reference(const Volume&, const TransferFunction&, const Camera&, const RenderSettings&, const ReferenceOptions&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
}  // namespace vkvol
