#include "vkvol/transfer_function.h"
namespace vkvol {
double alpha_from_extinction(double, double) { return 0; }
double extinction_from_alpha(double, double) { return 0; }
double correct_opacity(double, double, double) { return 0; }
glm::dvec4 TransferTable::lookup(double) const { return {}; }
Result<TransferFunction> TransferFunction::from_json(std::string_view, std::string_view) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
Result<TransferFunction> TransferFunction::load(const std::string&) { return make_error(ErrorCode::Unsupported, "not implemented yet"); }
TransferFunction TransferFunction::default_for(double, double, double) { return {}; }
Result<void> TransferFunction::validate() const { return {}; }
TransferTable TransferFunction::bake(double, double, int) const { return {}; }
}  // namespace vkvol
