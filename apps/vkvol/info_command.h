// `vkvol info`: what a volume holds, or which Vulkan devices there are.
#pragma once

#include <span>
#include <string>

#include "flags.h"
#include "transfer_flags.h"
#include "volume_flags.h"

namespace vkvol::cli {

struct InfoOptions {
  std::string source;  // FILE or demo:NAME
  bool list_devices = false;
  std::string histogram_plot;  // .svg or .png; empty: none
  TransferFlags transfer;
  VolumeFlags volume_flags;
};

Command info_command(InfoOptions& options);
int run_info(std::span<const std::string> args);
// `vkvol presets`: the named transfer functions, one line each.
Command presets_command();
int run_presets(std::span<const std::string> args);

}  // namespace vkvol::cli
