// Small generated volumes and transfer functions for GPU and reference tests.
#pragma once

#include <optional>

#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::test {

// A smooth field of three Gaussian blobs in [0,1] over the box [-1,1]^3, n^3 float voxels.
Volume smooth_blobs(int n, VoxelType type = VoxelType::Float32);
// Constant value everywhere.
Volume constant_volume(glm::ivec3 dims, double value, glm::dvec3 spacing = glm::dvec3(1.0));
// A colourful ramp with moderate opacity over normalized values: most of the range contributes.
TransferFunction ramp_tf(double max_alpha = 0.3, double reference_length = 0.05);
// A dense ball of radius `radius` in [-1, 1]³ with a soft edge (0.15 wide), n³ floats: with
// dense_tf, central rays reach alpha 0.999 halfway through the 0.7 ball, grazing ones never do.
Volume dense_ball(int n, double radius = 0.7);
// A normalised warm ramp over the data range (vkvol's default before the histogram-based one):
// clear up to 10 % of the range, 0.01 per reference length at 35 %, 0.08 at 65 %, 0.5 at the top.
TransferFunction normalized_ramp_tf(double reference_length);
// For dense_ball: colour varies with depth into the ball, so what an early-terminated pixel
// misses is not its front colour.
TransferFunction dense_tf();
// For demo:wax: clear below 0.5, a warm wax of σ 0.3 per 0.05 above, with translucency's
// transport colour `transport` (unset: 1 − α) and blur angle.
TransferFunction wax_tf(std::optional<glm::dvec3> transport, double blur_deg);

}  // namespace vkvol::test
