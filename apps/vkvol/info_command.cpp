#include "info_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "exit_status.h"
#include "histogram_plot.h"
#include "plan_report.h"
#include "vkvol/engine.h"
#include "vkvol/presets.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {
namespace {

std::string vec_text(glm::dvec3 v) {
  std::ostringstream ss;
  ss << v.x << ", " << v.y << ", " << v.z;
  return ss.str();
}

int list_devices() {
  auto devices = Engine::list_devices();
  if (!devices.ok()) {
    if (devices.error().code == ErrorCode::NoDevice) std::cout << "no Vulkan devices\n";
    return fail(devices.error());
  }
  if (devices->empty()) {
    std::cout << "no Vulkan devices\n";
    return fail(Error{ErrorCode::NoDevice, "the Vulkan loader lists no devices", 0});
  }
  // Columns as wide as their longest entry.
  std::vector<std::vector<std::string>> rows = {{"index", "name", "type", "api", "driver", "memory", "max 3D"}};
  for (const DeviceInfo& d : *devices)
    rows.push_back({std::to_string(d.index), d.name, d.type, d.api_version, d.driver, bytes_text(d.device_local_bytes),
                    std::to_string(d.max_image_dimension_3d)});
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c)
      line += row[c] + std::string(width[c] - row[c].size(), ' ') + (c + 1 < row.size() ? "  " : "");
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
  }
  return kExitOk;
}

// Percentiles, modes and a one-line log-count histogram.
void print_distribution(const Volume& v) {
  const Histogram& h = v.histogram();
  std::cout << "mean, sd:     " << format_number(h.mean()) << ", " << format_number(h.stddev()) << "\n";
  std::cout << "percentiles: ";
  for (double p : {1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0}) std::cout << " " << p << "%: " << format_number(h.percentile(p));
  std::cout << "\n";
  for (const HistogramMode& m : h.modes()) {
    std::cout << "mode:         " << format_number(m.value) << " (" << format_number(std::round(1000.0 * m.fraction) / 10.0)
              << " % of voxels, " << format_number(m.low) << " .. " << format_number(m.high) << ")\n";
  }
  // 64 columns over the binned span, heights by log count.
  constexpr int kColumns = 64;
  const char* kLevels[] = {" ", "\u2581", "\u2582", "\u2583", "\u2584", "\u2585", "\u2586", "\u2587", "\u2588"};
  std::vector<double> columns(kColumns, 0.0);
  for (int b = 0; b < h.bins(); ++b) columns[std::size_t(std::min(kColumns - 1, b * kColumns / h.bins()))] += double(h.counts()[std::size_t(b)]);
  double top = 0.0;
  for (double& c : columns) top = std::max(top, c = std::log1p(c));
  std::string line;
  for (double c : columns) line += kLevels[top > 0.0 ? int(std::lround(8.0 * c / top)) : 0];
  std::cout << "histogram:    |" << line << "| " << format_number(h.low()) << " .. " << format_number(h.high())
            << " (log counts)\n";
}

// The transfer function a render with the same flags would use, and the plot of it over the
// histogram when one is asked for.
int describe_transfer_function(const InfoOptions& o, const Volume& v) {
  Scene scene;
  if (auto applied = o.transfer.apply_to(scene); !applied.ok()) return fail(applied.error());
  auto resolved = resolve_scene(scene, v);
  if (!resolved.ok()) return fail(resolved.error());
  if (!o.transfer.tf && !o.transfer.window) {
    const DefaultTransfer d = default_transfer_function(v);
    std::cout << "default tf:   " << d.preset << ": " << d.reason << "\n";
  } else {
    std::cout << "tf:           " << resolved->tf_source << "\n";
  }
  if (o.histogram_plot.empty()) return kExitOk;
  const std::string name = std::filesystem::path(o.source).filename().string();
  const Chart chart = histogram_chart(v.histogram(), resolved->tf, "histogram and transfer function: " + name,
                                      resolved->tf_source);
  if (auto written = write_chart(o.histogram_plot, chart); !written.ok()) return fail(written.error());
  std::cout << "histogram plot: " << o.histogram_plot << "\n";
  return kExitOk;
}

int describe_volume(const InfoOptions& o) {
  LoadOptions load;
  o.volume_flags.apply_to(load);
  auto loaded = load_volume(o.source, load);
  if (!loaded.ok()) return fail(loaded.error());
  const Volume& v = *loaded;
  const glm::ivec3 d = v.dims();
  const Box box = v.bounds();
  // The engine uploads the voxels as a 3D texture of their own type, so it needs what the host holds.
  const std::uint64_t texture_bytes = static_cast<std::uint64_t>(v.voxel_count()) * voxel_size_bytes(v.type());
  std::cout << "source:       " << o.source << "\n";
  if (!v.description.empty()) std::cout << "description:  " << v.description << "\n";
  std::cout << "dims:         " << d.x << "x" << d.y << "x" << d.z << "\n"
            << "type:         " << to_string(v.type()) << "\n"
            << "spacing:      " << vec_text(v.spacing()) << "\n"
            << "origin:       " << vec_text(v.origin()) << "\n"
            << "box:          [" << vec_text(box.min) << "] .. [" << vec_text(box.max) << "]\n"
            << "value range:  " << v.value_min() << " .. " << v.value_max() << "\n"
            << "host bytes:   " << v.size_bytes() << " (" << bytes_text(v.size_bytes()) << ")\n"
            << "GPU texture:  " << texture_bytes << " (" << bytes_text(texture_bytes) << ")\n"
            // One 2D array per axis, each holding every voxel once; built on first axis-aligned render.
            << "axis-aligned stacks: " << 3 * texture_bytes << " bytes (" << bytes_text(3 * texture_bytes) << ")\n";
  if (v.anatomy) std::cout << "orientation:  patient frame (default view: anterior, superior up)\n";
  print_distribution(v);
  return describe_transfer_function(o, v);
}

}  // namespace

Command info_command(InfoOptions& o) {
  Command c;
  c.name = "info";
  c.usage = "vkvol info FILE|demo:NAME [options]\nvkvol info --devices";
  c.summary = "Prints dims, spacing, box, type, value range and memory of a volume, its value distribution "
              "(percentiles, modes, a log histogram) and the transfer function a render with the same transfer "
              "function flags would use, or lists the Vulkan devices (exit status 3 when there are none).";
  c.groups.push_back({"",
                      {flag::on("--devices", "list the Vulkan devices instead", o.list_devices),
                       {"--histogram", "FILE.svg|FILE.png",
                        "write a plot of the histogram with the transfer function over it", "none",
                        [&o](std::string_view v) -> Result<void> {
                          VKVOL_ASSIGN(o.histogram_plot, value::nonempty("--histogram", v));
                          VKVOL_TRY(chart_format_of(o.histogram_plot));
                          return {};
                        }}}});
  c.groups.push_back(transfer_flag_group(o.transfer));
  c.groups.push_back(volume_flag_group(o.volume_flags));
  return c;
}

int run_info(std::span<const std::string> args) {
  InfoOptions o;
  const Command command = info_command(o);
  std::vector<std::string> operands;
  if (const auto done = parse_or_exit(command, args, operands)) return *done;
  if (!operands.empty()) o.source = operands.front();
  if (o.list_devices) return list_devices();
  if (o.source.empty()) return fail("vkvol info: expected a volume (FILE or demo:NAME) or --devices", kExitUsage);
  return describe_volume(o);
}

Command presets_command() {
  Command c{"presets", "vkvol presets", "Lists the named transfer functions --tf takes, one line each."};
  c.max_operands = 0;
  return c;
}

int run_presets(std::span<const std::string> args) {
  const Command c = presets_command();
  std::vector<std::string> operands;
  if (const auto done = parse_or_exit(c, args, operands)) return *done;
  std::size_t width = 0;
  for (const Preset& p : presets()) width = std::max(width, p.name.size());
  for (const Preset& p : presets())
    std::cout << p.name << std::string(width - p.name.size() + 2, ' ') << p.summary << "\n";
  return kExitOk;
}

}  // namespace vkvol::cli
