// The checks every renderer, the GPU techniques and the CPU reference alike, makes of a frame's
// inputs before it uses them, so both refuse the same inputs with the same message.
#pragma once

#include <span>

#include "vkvol/camera.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol {

// Settings, transfer function, camera (against `box`, including finite matrices at the image's
// aspect) and every light; a light's error names it as a scene does ("lights[0].intensity ...").
Result<void> validate_frame(const Box& box, const TransferFunction& tf, const Camera& camera,
                            std::span<const Light> lights, const RenderSettings& settings);

}  // namespace vkvol
