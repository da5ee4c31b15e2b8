// Reference images for the bench: rendered once by the CPU reference and kept on disk under a
// hash of everything they depend on, so a rerun (or another sweep of the same scene) reuses them.
#pragma once

#include <functional>
#include <string>

#include "bench/sweep.h"
#include "vkvol/image.h"
#include "vkvol/reference.h"

namespace vkvol::cli {

class ReferenceCache {
 public:
  explicit ReferenceCache(std::string dir) : dir_(std::move(dir)) {}

  // The reference of `technique`'s optical model for the case at this camera and size; `rendering`
  // is called before a render that is not cached (for progress).
  Result<Image> get(const SceneCase& c, const Camera& camera, const RenderSettings& settings,
                    const ReferenceOptions& options, const std::function<void()>& rendering) const;

  // Multiple scattering of the case's lit medium (render_multiple_scattering), with its estimated
  // relative noise (kept beside the image).
  struct Traced {
    Image image;
    double relative_noise = 0.0;
  };
  Result<Traced> get_multiple_scattering(const SceneCase& c, const Camera& camera, const RenderSettings& settings,
                                         const MultipleScatteringOptions& options,
                                         const std::function<void()>& rendering) const;

 private:
  std::string dir_;
};

// Everything the reference image depends on: the voxels, the baked table, camera, lights, size,
// background and the reference's own settings, hashed.
std::string reference_key(const SceneCase& c, const Camera& camera, const RenderSettings& s, const ReferenceOptions& ro);

}  // namespace vkvol::cli
