// What the shading pass draws a sphere as: a tessellation of the size its image asks for
// (sphereLodFor), or, where nothing else comes near it, the octagon around its outline
// (drawsSilhouette). Either way its pixels are shaded on the analytic sphere (shade_main.glsl);
// the polygon only finds them, and its depth decides what hides what.
#pragma once
#include <array>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "scene/mesh.h"
#include "scene/scene.h"

namespace prism {

// The tessellation the shading pass draws sphere `o` with at `time`, seen by the scene's camera in
// an image `height` pixels high: the coarsest of scene.geometry.sphereLods whose circumscribed
// polygon lies at most PRISM_SPHERE_LOD_PIXELS in front of the sphere on the screen (by
// r (1/cos a - 1), at the sphere's point nearest the camera), the finest with the camera inside it
// or with `finest` (textured materials: their texture coordinates are the polygon's). Without
// LODs (a scene not made by the loader), the object's own range at PRISM_SPHERE_SEGMENTS.
SphereLod sphereLodFor(const Scene& scene, const Object& o, double time, uint32_t height, bool finest = false);

// Whether sphere `object` may be drawn at `time` as its silhouette (an octagon facing the camera,
// silhouettePlacement) with no pixel changed: the scene has the octagon
// (sphereLods), the sphere's scale is uniform, its ball of PRISM_SILHOUETTE_SCALE times its radius
// lies wholly between the view's near and far planes, and no other object's bounds (`bounds`:
// every object's at `time`, objectBounds) come within it. That ball holds the octagon and every
// tessellation (the coarsest's vertices lie at 1 / cos a = 1.073 of the radius), so along a
// pixel's ray either polygon's point lies in a stretch of the ray that no other object's surface
// does, and the depth test orders them the same against everything else; the pixels left after
// the fragment shader's discard are the sphere's either way. The material's side (textured,
// double-sided, BLEND, the camera inside it) is the caller's.
bool drawsSilhouette(const Scene& scene, uint32_t object, double time, std::span<const std::array<glm::vec3, 2>> bounds);

// The model matrix that places the octagon (makeOctagon: z = 0, counter-clockwise seen from +z)
// around sphere `o`'s outline seen from `camera` at `time`, facing the camera: in perspective the
// circle where the cone from the eye touches the sphere (centre c - (r^2 / d) u, radius
// r sqrt(d^2 - r^2) / d, u the direction from the eye to c, d the distance), orthographic the
// great circle across the view; its x and y columns PRISM_SILHOUETTE_SCALE times that radius
// long, its z column towards the camera. Made on the host, in double precision: the shading pass's
// vertex shader only applies it. (Reading the camera's position from the frame's uniform block in
// that vertex shader made llvmpipe's resident memory grow by about 1 MiB a frame; the soak test.)
glm::mat4 silhouettePlacement(const Camera& camera, const Object& o, double time);

}  // namespace prism
