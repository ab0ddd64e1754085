#version 460
#extension GL_GOOGLE_include_directive : require
// The shading pass's objects, shadowed from the lights' shadow maps (ShadowMapPass; shade_main.glsl).
#define PRISM_SHADOW_MAPS 1
#include "shade_main.glsl"
