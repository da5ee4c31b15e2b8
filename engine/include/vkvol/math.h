// The GLM vector and matrix types the API is written in.
//
// The library calls GLM's explicit forms (depth 0..1, right-handed), so it neither depends on nor
// sets the application's GLM configuration: an OpenGL application's own glm::perspective keeps
// its -1..1 depth. Options that change the *layout* of these types (aligned gentypes, SIMD) would
// change the ABI between the application and the library, so they are refused here.
#pragma once

#include <glm/glm.hpp>

static_assert(sizeof(glm::dvec3) == 3 * sizeof(double) && sizeof(glm::dvec4) == 4 * sizeof(double) &&
                  sizeof(glm::dmat4) == 16 * sizeof(double) && sizeof(glm::ivec3) == 3 * sizeof(int) &&
                  sizeof(glm::vec4) == 4 * sizeof(float),
              "vkvol's API needs GLM's default (packed) type layout; do not define "
              "GLM_FORCE_DEFAULT_ALIGNED_GENTYPES or GLM_FORCE_ALIGNED for code that includes vkvol headers");
