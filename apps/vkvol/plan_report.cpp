#include "plan_report.h"

#include <sstream>

namespace vkvol::cli {

std::string bytes_text(std::uint64_t bytes) {
  std::ostringstream ss;
  ss.precision(1);
  ss << std::fixed;
  if (bytes >= (1ull << 30)) {
    ss << static_cast<double>(bytes) / static_cast<double>(1ull << 30) << " GiB";
  } else if (bytes >= (1ull << 20)) {
    ss << static_cast<double>(bytes) / static_cast<double>(1ull << 20) << " MiB";
  } else if (bytes >= (1ull << 10)) {
    ss << static_cast<double>(bytes) / 1024.0 << " KiB";
  } else {
    ss << bytes << " B";
  }
  return ss.str();
}

void print_plan(std::ostream& out, const RenderPlan& plan) {
  out << "plan: " << to_string(plan.requested);
  if (plan.technique != plan.requested) out << " (runs as " << to_string(plan.technique) << ")";
  out << ", pruning " << (plan.pruned ? "on" : "off") << "\n";
  out << "  passes per slice: " << plan.eye_passes_per_slice << " eye, " << plan.light_passes_per_slice << " light\n";
  out << "  slices: " << plan.slices << " planned, " << plan.slices_drawn << " drawn after skipping (tight box "
      << static_cast<long>(plan.drawn_box_fraction * 1000.0 + 0.5) / 10.0 << "% of the volume)\n";
  out << "  draws: " << plan.eye_draws << " eye, " << plan.light_draws << " light\n";
  for (const PlanTerm& t : plan.terms)
    out << "  term " << t.name << ": " << (t.on ? "on" : "off") << " (" << t.reason << ")\n";
  for (const PlanBuffer& b : plan.buffers) {
    out << "  buffer " << b.name << ": " << (b.count > 1 ? std::to_string(b.count) + " x " : "") << b.format << " "
        << b.width;
    if (b.height > 1 || b.depth > 1) out << "x" << b.height;
    if (b.depth > 1) out << "x" << b.depth;
    out << ", " << bytes_text(b.bytes) << " (" << b.bytes << " B)\n";
  }
  out << "  device memory: " << bytes_text(plan.device_bytes) << " (" << plan.device_bytes << " B)\n";
}

}  // namespace vkvol::cli
