// The flags that choose a transfer function (`--tf`, `--window`, `--level`), shared by every
// command that shows or renders one.
#pragma once

#include <optional>
#include <string>

#include "flags.h"
#include "vkvol/scene.h"

namespace vkvol::cli {

struct TransferFlags {
  std::optional<std::string> tf;  // a preset name, or FILE[#ENTRY]
  std::optional<double> window, level;
  std::optional<SurfaceShading> surface;  // --surface
  std::optional<IndirectModel> indirect;  // --indirect

  // Overrides the scene's transfer function and window with the flags given; an imported file's
  // warnings are printed. Fails on an unreadable file, or a window without a level.
  Result<void> apply_to(Scene& scene) const;
};

FlagGroup transfer_flag_group(TransferFlags& flags);

// `spec` (a preset name, or FILE[#ENTRY]) as the scene's transfer function; a file's warnings
// are printed.
Result<void> set_transfer_function(const std::string& spec, Scene& scene);

}  // namespace vkvol::cli
