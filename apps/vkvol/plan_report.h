// Printing what the engine reports: the render plan (`--explain`) and byte counts.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "vkvol/render_plan.h"

namespace vkvol::cli {

// "12.6 MiB"
std::string bytes_text(std::uint64_t bytes);
// The render plan, one fact a line.
void print_plan(std::ostream& out, const RenderPlan& plan);

}  // namespace vkvol::cli
