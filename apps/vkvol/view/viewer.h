// The viewer's session: the window (or an offscreen engine), the view model driven by live or
// replayed input, reduced frames while the input moves and the full frame once it rests,
// screenshots, recordings and the frames written for --frames.
#pragma once

#include "view/view_command.h"
#include "vkvol/scene.h"

namespace vkvol::cli {

// Opens the window (or the offscreen engine) first, so a missing display is said before a large
// volume loads; then loads the scene's volume and runs the session. Returns the exit status.
int run_viewer(const ViewOptions& options, const Scene& scene);

}  // namespace vkvol::cli
