#version 460
#extension GL_GOOGLE_include_directive : require
// shade_map.frag with the objects read as a uniform block (trace.glsl: PRISM_UNIFORM_OBJECTS).
#define PRISM_SHADOW_MAPS 1
#define PRISM_UNIFORM_OBJECTS 1
#include "shade_main.glsl"
