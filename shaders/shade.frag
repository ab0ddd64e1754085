#version 460
#extension GL_GOOGLE_include_directive : require
// The shading pass's objects, shadowed by shadow rays or not at all (shade_main.glsl).
#include "shade_main.glsl"
