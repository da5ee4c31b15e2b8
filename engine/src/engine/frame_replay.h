// Command-buffer replay (EngineTuning::replay): what the last frame was recorded from and what
// it reported, so an identical frame submits the same commands again instead of recording.
// Anything else that records into the images a frame uses (a new volume, the probe, a light-buffer
// readback) must forget() it.
#pragma once

#include <optional>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/diagnostics.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/transfer_function.h"

namespace vkvol {

class FrameReplay {
 public:
  struct Inputs {
    TransferFunction tf;
    Camera camera;
    std::vector<Light> lights;
    RenderSettings settings;
    EngineTuning tuning;
    bool operator==(const Inputs&) const = default;
  };
  // What the recorded frame reported, for RenderStats.
  struct Results {
    int slices = 0;
    double slice_spacing_world = 0.0;
    double fragments = 0.0;
    int light_passes_drawn = 0;
    Box draw_box;
    Technique technique = Technique::ViewAligned;
  };

  // The last recording may be submitted again for `inputs`. The first repeat records once more:
  // its images start from the state the frame leaves them in, so its commands (and not the first
  // frame's) are the ones safe to replay.
  bool can_replay(const Inputs& inputs) const { return inputs_ && *inputs_ == inputs && times_ >= 2; }
  void replayed() { ++replays_; }
  // Called before recording: a failure below leaves nothing to replay.
  void recording() { inputs_.reset(); }
  void recorded(Inputs inputs, const Results& results, bool same_as_last) {
    times_ = same_as_last ? times_ + 1 : 1;
    inputs_ = std::move(inputs);
    replays_ = 0;
    results_ = results;
  }
  bool same_as_last(const Inputs& inputs) const { return inputs_ && *inputs_ == inputs; }
  void forget() { *this = FrameReplay{}; }

  const Results& results() const { return results_; }
  bool replaying() const { return replays_ > 0; }

 private:
  std::optional<Inputs> inputs_;
  int times_ = 0;    // consecutive recordings from equal inputs
  int replays_ = 0;  // submissions since the last recording
  Results results_;
};

}  // namespace vkvol
