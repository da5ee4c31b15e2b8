// Small generated volumes and transfer functions for GPU and reference tests.
#pragma once

#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::test {

// A smooth field of three Gaussian blobs in [0,1] over the box [-1,1]^3, n^3 float voxels.
Volume smooth_blobs(int n, VoxelType type = VoxelType::Float32);
// Constant value everywhere.
Volume constant_volume(glm::ivec3 dims, double value, glm::dvec3 spacing = glm::dvec3(1.0));
// A colourful ramp with moderate opacity over normalized values: most of the range contributes.
TransferFunction ramp_tf(double max_alpha = 0.3, double reference_length = 0.05);

}  // namespace vkvol::test
