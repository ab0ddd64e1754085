#version 460
#extension GL_GOOGLE_include_directive : require
// The probe render (probe_render.glsl), the objects read as a uniform block (PRISM_UNIFORM_OBJECTS:
// where they fit the device's maxUniformBufferRange, objectsFitUniformBlock).
#define PRISM_UNIFORM_OBJECTS 1
#include "probe_render.glsl"
