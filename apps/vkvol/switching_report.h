// `vkvol switching-report`: sweeps the camera about an axis across an axis-aligned stack switch
// and measures, per frame, how much each technique's image changes and how far it is from the CPU
// reference; writes an image strip around the switch and times both techniques.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "flags.h"
#include "vkvol/render_settings.h"

namespace vkvol::cli {

struct SwitchingReportOptions {
  std::string scene_path;
  std::optional<std::string> volume, tf_path;
  double from_deg = 40.0, to_deg = 50.0, step_deg = 0.1;
  int axis = 1;                        // rotation axis: 0 x, 1 y, 2 z
  int slices = 0;                      // 0: every voxel plane of the stack
  glm::ivec2 size{64, 64};             // small: the reference renders every frame
  glm::ivec2 timing_size{512, 512};
  int timing_repeats = 5;              // 0: no timing
  double reference_step = 0.0;         // 0: the reference's default (a quarter voxel)
  std::optional<Precision> precision;  // default 32f: the differences measured are small
  std::string strip_path, csv_path, device;
};

Command switching_report_command(SwitchingReportOptions& options);
// `args` are the words after "switching-report". Prints its table on stdout.
int run_switching_report(std::span<const std::string> args);

}  // namespace vkvol::cli
