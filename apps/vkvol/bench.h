// `vkvol bench`: speed against error. Sweeps technique × slice count × buffer precision ×
// light-buffer size over one or more scenes; per point it times frames (GPU timestamps, per pass,
// and the host clock), measures the error against a converged CPU reference (cached on disk), and
// writes CSV, JSON, a Markdown table and an SVG speed-vs-error plot with the Pareto front. It also
// measures the device's fragment-throughput ceiling. Columns: docs/PERFORMANCE.md.
#pragma once

#include <string>
#include <vector>

namespace vkvol::cli {

// `args` are the words after "bench". Progress on stderr, the table on stdout; returns the exit
// status (0 success, 1 runtime failure, 2 usage error).
int run_bench(const std::vector<std::string>& args);
std::string bench_help_text();

}  // namespace vkvol::cli
