#version 460
#extension GL_GOOGLE_include_directive : require
// The probe render (probe_render.glsl), the objects read from a storage buffer.
#include "probe_render.glsl"
