// A camera inside a closed object (issue 15, part 4): the shading pass draws the object's inner
// faces and shades them from inside (exact Fresnel from the inside, total internal reflection, the
// walk inside the object, Beer-Lambert from the camera); the reference starts its rays in the
// object's medium. Measured against the reference, and against what was drawn before (the scene
// as if the object were not there).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/image_compare.h"
#include "io/paths.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {

struct Views {
  prism::ImageData shading, reference, without;  // display images; `without`: the shading pass without the object
};

prism::ImageData render(const prism::Context& ctx, const prism::Scene& s, bool reference, bool hdr = false) {
  prism::RenderSettings rs;
  rs.width = 128;
  rs.height = 72;
  rs.reference = reference;
  prism::Renderer r(ctx, s, rs);
  r.renderFrame(0.0, prism::TimingClock::Fenced);
  return hdr ? r.readHdr() : r.readDisplay();
}

// The dynamic demo's park, a red and a gold sphere and a ground, with `enclosure` (an object's JSON)
// around the camera at `eye` looking at `target`.
prism::Scene scene(const std::string& enclosure, const std::string& eye, const std::string& target) {
  const std::string env = (prism::assetDirectory() / "env" / "rooitou_park_1k.hdr").string();
  return prism::parseScene(R"({"camera": {"position": )" + eye + R"(, "target": )" + target + R"(, "fovY": 60},
      "environment": {"file": ")" + env + R"("},
      "materials": {"glass": {"baseColor": [1, 1, 1], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "water": {"baseColor": [1, 1, 1], "roughness": 0, "ior": 1.33, "transmission": 1,
                              "attenuationColor": [0.6, 0.85, 0.9], "attenuationDistance": 3},
                    "mirror": {"baseColor": [0.95, 0.95, 0.95], "metallic": 1, "roughness": 0},
                    "red": {"baseColor": [0.8, 0.08, 0.05], "roughness": 0.4},
                    "gold": {"baseColor": [1.0, 0.78, 0.34], "metallic": 1, "roughness": 0.3},
                    "ground": {"baseColor": [0.16, 0.15, 0.13], "roughness": 0.9}},
      "objects": [)" + (enclosure.empty() ? "" : enclosure + ",") + R"(
        {"type": "sphere", "center": [2.2, 0, 0], "radius": 0.45, "material": "red"},
        {"type": "sphere", "center": [-2.2, 0.3, 0], "radius": 0.4, "material": "gold"},
        {"type": "sphere", "center": [0, -101, 0], "radius": 100, "material": "ground"}],
      "lights": [{"type": "directional", "direction": [-0.4, -1, -0.3], "intensity": 1}],
      "probe": {"size": 128}})",
                           "inside", ".");
}

Views views(const prism::Context& ctx, const std::string& enclosure, const std::string& eye, const std::string& target) {
  const prism::Scene with = scene(enclosure, eye, target), without = scene("", eye, target);
  EXPECT_EQ(prism::containingObject(with, with.camera.position, 0.0), 0) << "the camera is inside";
  return {render(ctx, with, false), render(ctx, with, true), render(ctx, without, false)};
}

// Display RMSE of the shading pass against the reference within `bound`, and at most `share` of
// what drawing the scene without the object gave (the capture before the camera's inside was seen).
void expectSeenFromInside(const Views& v, const char* what, double bound, double share) {
  const double error = prism::compareImages(v.shading, v.reference).rmse, before = prism::compareImages(v.without, v.reference).rmse;
  std::printf("%s: display RMSE against the reference %.4f (as if the object were not there: %.4f)\n", what, error, before);
  EXPECT_LT(error, bound) << what;
  EXPECT_LT(error, share * before) << what;
}

}  // namespace

TEST_F(GpuTest, CameraInsideAGlassSphereSeesTheWorldRefracted) {
  // The issue's case: IOR 1.5, radius 1, the camera 0.2 from its centre (the probe's place).
  const Views v = views(*ctx, R"({"type": "sphere", "radius": 1, "material": "glass", "hero": true})", "[0.2, 0, 0]", "[0.2, 0, -3]");
  // Measured 0.016 (0.092 before: the capture was the scene without the sphere).
  expectSeenFromInside(v, "inside a glass sphere", 0.03, 0.4);
}

TEST_F(GpuTest, CameraInsideABoxOfWaterAndAWaterMesh) {
  // A box of water (absorbing: Beer-Lambert from the camera), and a closed mesh of water (a cube
  // of flat faces, found inside by its crossings), both looking away from the near spheres (which
  // the probe would place at infinity: its own limit, not the inside's). Measured 0.047 and 0.049
  // (0.164 and 0.152 before). A glass cube's corners trap light by total internal reflection: there
  // the walk's 8 exits and the reference's 10-deep tree end differently (0.14), so water is used.
  expectSeenFromInside(views(*ctx, R"({"type": "box", "halfExtents": [1.5, 1, 1.5], "material": "water", "hero": true})",
                             "[0.3, 0.2, 0.5]", "[0.3, 0, -3]"),
                       "inside a box of water", 0.06, 0.4);
  const std::filesystem::path cube = std::filesystem::temp_directory_path() / "prism_inside_cube.obj";
  std::ofstream(cube) << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                         "vn 1 0 0\nvn -1 0 0\nvn 0 1 0\nvn 0 -1 0\nvn 0 0 1\nvn 0 0 -1\n"
                         "f 2//1 3//1 7//1\nf 2//1 7//1 6//1\nf 1//2 5//2 8//2\nf 1//2 8//2 4//2\n"
                         "f 4//3 8//3 7//3\nf 4//3 7//3 3//3\nf 1//4 2//4 6//4\nf 1//4 6//4 5//4\n"
                         "f 5//5 6//5 7//5\nf 5//5 7//5 8//5\nf 1//6 4//6 3//6\nf 1//6 3//6 2//6\n";
  expectSeenFromInside(views(*ctx, R"({"type": "mesh", "file": ")" + cube.string() + R"(", "scale": 1.4, "material": "water", "hero": true})",
                             "[0.3, 0.2, 0.5]", "[0.3, 0, -3]"),
                       "inside a water mesh", 0.06, 0.4);
}

TEST_F(GpuTest, CameraInsideAMirrorSphereSeesNoDaylight) {
  // A closed mirror lets no light in: the environment must not show (it did: the capture showed
  // the park as if the sphere were not there). Lit only by what is inside (nothing here).
  const prism::Scene s = scene(R"({"type": "sphere", "center": [0, 0.6, 0], "radius": 1.5, "material": "mirror", "hero": true})",
                               "[0, 0.8, 0.5]", "[1, 0, -1]");
  ASSERT_EQ(prism::containingObject(s, s.camera.position, 0.0), 0);
  for (bool reference : {false, true}) {
    const prism::ImageData hdr = render(*ctx, s, reference, true);
    double mean = 0.0;
    for (size_t k = 0; k < hdr.pixels.size(); k += 4) mean += hdr.pixels[k] + hdr.pixels[k + 1] + hdr.pixels[k + 2];
    mean /= 3.0 * double(hdr.pixels.size() / 4);
    std::printf("inside a mirror sphere, %s: mean radiance %.5f\n", reference ? "reference" : "shading pass", mean);
    EXPECT_LT(mean, 1e-3) << (reference ? "reference" : "shading pass");
  }
}
