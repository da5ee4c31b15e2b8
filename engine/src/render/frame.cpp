#include "render/frame.h"

namespace vkvol::render {

glm::vec4 table_map(const Frame& frame) {
  const glm::dvec2 to_table = TransferTexture::value_to_texcoord(frame.table_data);
  return glm::vec4(float(frame.volume.sample_scale() * to_table.x),
                   float(frame.volume.sample_bias() * to_table.x + to_table.y), 0.0f, 0.0f);
}

}  // namespace vkvol::render
