// `vkvol switching-report`: sweeps the camera about an axis across an axis-aligned stack switch
// and measures, per frame, how much each technique's image changes and how far it is from the CPU
// reference; writes an image strip around the switch and times both techniques.
#pragma once

#include <string>
#include <vector>

namespace vkvol::cli {

// `args` are the words after "switching-report". Prints its table on stdout and errors as one
// line on stderr; returns the exit status (0 success, 1 runtime failure, 2 usage error).
int run_switching_report(const std::vector<std::string>& args);
std::string switching_report_help_text();

}  // namespace vkvol::cli
