#include "info_command.h"

#include <iostream>
#include <sstream>
#include <vector>

#include "exit_status.h"
#include "plan_report.h"
#include "vkvol/engine.h"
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
  return kExitOk;
}

}  // namespace

Command info_command(InfoOptions& o) {
  Command c;
  c.name = "info";
  c.usage = "vkvol info FILE|demo:NAME [options]\nvkvol info --devices";
  c.summary = "Prints dims, spacing, box, type, value range and memory of a volume, or lists the Vulkan devices "
              "(exit status 3 when there are none).";
  c.groups.push_back({"",
                      {flag::on("--devices", "list the Vulkan devices instead", o.list_devices)}});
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

}  // namespace vkvol::cli
