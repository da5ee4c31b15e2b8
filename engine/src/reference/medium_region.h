// Where the reference's medium is: inside the volume's box and inside every clip half-space
// (RenderSettings::clip_half_spaces). Outside it σ = 0, for eye rays and light paths alike.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "vkvol/render_settings.h"
#include "vkvol/volume.h"

namespace vkvol::reference {

struct MediumRegion {
  Box box;
  std::vector<ClipPlane> clips;

  bool contains(glm::dvec3 p) const {
    if (!(p.x >= box.min.x && p.y >= box.min.y && p.z >= box.min.z && p.x <= box.max.x && p.y <= box.max.y &&
          p.z <= box.max.z))
      return false;
    for (const ClipPlane& c : clips)
      if (c.distance(p) < 0.0) return false;
    return true;
  }
};

}  // namespace vkvol::reference
