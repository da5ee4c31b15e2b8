// The transfer function's JSON form as a parsed value, so the scene file can embed it inline and
// report errors under its own key path ("transfer_function.points[2].alpha").
#pragma once

#include "scene/json_util.h"
#include "vkvol/transfer_function.h"

namespace vkvol {

Result<TransferFunction> transfer_function_from_json(const json_util::Json& j,
                                                     const json_util::Where& where);

}  // namespace vkvol
