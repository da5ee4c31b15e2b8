// Specialization constants every slice fragment shader may read (render/frame.h): what the frame's
// camera and light are. A perspective eye's ray and a point light's direction vary per fragment,
// an orthographic eye's and a directional light's do not; the pipeline compiles only the case the
// frame draws, since a CPU driver evaluates both sides of a select for every fragment.
#ifndef VKVOL_FRAME_CONSTANTS_GLSL
#define VKVOL_FRAME_CONSTANTS_GLSL

layout(constant_id = 3) const bool kPerspectiveEye = true;
layout(constant_id = 4) const bool kPointLight = false;

#endif
