// Limits on values a caller passes in, shared by every header that takes them.
#pragma once

namespace vkvol {

// The largest light intensity, light colour component or background component accepted: far
// above any physical scene, and far enough below the float range (3.4e38) that the products the
// shaders form stay finite in 32-bit buffers.
inline constexpr double kMaxRadiance = 1e30;

}  // namespace vkvol
