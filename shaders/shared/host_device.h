// Lets one struct definition serve both GLSL and C++ (GLM types on the host).
#ifndef VKVOL_HOST_DEVICE_H
#define VKVOL_HOST_DEVICE_H
#ifdef __cplusplus
#include <glm/glm.hpp>
#include <cstdint>
#define VKVOL_GPU_NAMESPACE_BEGIN namespace vkvol::gpu { using mat4 = glm::mat4; using vec4 = glm::vec4; using uint = std::uint32_t;
#define VKVOL_GPU_NAMESPACE_END }
#else
#define VKVOL_GPU_NAMESPACE_BEGIN
#define VKVOL_GPU_NAMESPACE_END
#endif
#endif
