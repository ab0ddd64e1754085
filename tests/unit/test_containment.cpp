// containingObject: which closed object a camera is inside (the shading pass and the reference
// then see that object from inside).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scene/scene.h"

namespace fs = std::filesystem;

namespace {

prism::Scene parse(const std::string& objects, const fs::path& dir = ".") {
  return prism::parseScene(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}}, "objects": [)" + objects + "]}",
                           "containment.json", dir);
}

}  // namespace

TEST(Containment, AnalyticShapesAsPlacedAndTurned) {
  const prism::Scene s = parse(R"(
    {"type": "sphere", "center": [1, 0, 0], "radius": 0.5, "material": "m"},
    {"type": "box", "center": [0, 0, 4], "halfExtents": [1, 0.2, 0.2], "rotation": [0, 45, 0], "material": "m"},
    {"type": "plane", "center": [0, -1, 0], "size": [10, 10], "material": "m"})");
  EXPECT_EQ(prism::containingObject(s, {1.2f, 0.0f, 0.0f}, 0.0), 0);
  EXPECT_EQ(prism::containingObject(s, {1.0f, 0.45f, 0.0f}, 0.0), 0);
  EXPECT_EQ(prism::containingObject(s, {1.6f, 0.0f, 0.0f}, 0.0), -1);
  EXPECT_EQ(prism::containingObject(s, {1.4f, 0.4f, 0.0f}, 0.0), -1) << "inside the bounds, outside the sphere";
  // The box's long axis turned 45 degrees about Y: along (1, 0, -1) from its centre.
  EXPECT_EQ(prism::containingObject(s, {0.6f, 0.0f, 3.4f}, 0.0), 1);
  EXPECT_EQ(prism::containingObject(s, {0.6f, 0.0f, 4.6f}, 0.0), -1) << "inside the bounds, across the turned box";
  EXPECT_EQ(prism::containingObject(s, {0.0f, -1.0f, 0.0f}, 0.0), -1) << "a plane encloses nothing";
}

TEST(Containment, TheInnermostOfNestedObjectsAndAnimation) {
  const prism::Scene s = parse(R"(
    {"type": "sphere", "radius": 3, "material": "m"},
    {"type": "box", "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
    {"type": "sphere", "center": [2, 0, 0], "radius": 0.3, "material": "m",
     "animation": {"orbit": {"center": [0, 0, 0], "axis": [0, 1, 0], "period": 4}}})");
  EXPECT_EQ(prism::containingObject(s, {0.1f, 0.1f, 0.1f}, 0.0), 1);
  EXPECT_EQ(prism::containingObject(s, {1.0f, 0.0f, 0.0f}, 0.0), 0);
  EXPECT_EQ(prism::containingObject(s, {2.0f, 0.0f, 0.0f}, 0.0), 2);
  // A quarter period later the small sphere has orbited a quarter turn away.
  EXPECT_EQ(prism::containingObject(s, {2.0f, 0.0f, 0.0f}, 1.0), 0);
}

TEST(Containment, MeshesByTheParityOfTheirCrossings) {
  const fs::path dir = fs::temp_directory_path() / "prism_containment";
  fs::create_directories(dir);
  // An open square (two triangles) in y = 0: no point is inside it.
  std::ofstream(dir / "square.obj") << "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3\nf 1 3 4\n";
  const prism::Scene s = parse(R"(
    {"type": "torus", "majorRadius": 1, "minorRadius": 0.3, "material": "m"},
    {"type": "mesh", "file": "square.obj", "center": [0, 0, 5], "material": "m"})",
                               dir);
  EXPECT_EQ(prism::containingObject(s, {1.0f, 0.0f, 0.0f}, 0.0), 0) << "in the tube";
  EXPECT_EQ(prism::containingObject(s, {0.0f, 0.1f, -1.1f}, 0.0), 0);
  EXPECT_EQ(prism::containingObject(s, {0.0f, 0.0f, 0.0f}, 0.0), -1) << "the hole";
  EXPECT_EQ(prism::containingObject(s, {1.0f, 0.4f, 0.0f}, 0.0), -1) << "above the tube";
  for (float y : {-1e-3f, 1e-3f}) EXPECT_EQ(prism::containingObject(s, {0.1f, y, 5.2f}, 0.0), -1) << "an open mesh";
}

TEST(Containment, ARoomWhoseFacesTurnInwardsIsNotAnInside) {
  // The same closed cube twice: faces counter-clockwise from outside (an object) and from inside
  // (a room, as interiors are modelled): only the first is an inside to see.
  const fs::path dir = fs::temp_directory_path() / "prism_containment";
  fs::create_directories(dir);
  const char* v = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
  const char* outward = "f 2 3 7\nf 2 7 6\nf 1 5 8\nf 1 8 4\nf 4 8 7\nf 4 7 3\nf 1 2 6\nf 1 6 5\nf 5 6 7\nf 5 7 8\nf 1 4 3\nf 1 3 2\n";
  const char* inward = "f 2 7 3\nf 2 6 7\nf 1 8 5\nf 1 4 8\nf 4 7 8\nf 4 3 7\nf 1 6 2\nf 1 5 6\nf 5 7 6\nf 5 8 7\nf 1 3 4\nf 1 2 3\n";
  std::ofstream(dir / "outward.obj") << v << outward;
  std::ofstream(dir / "inward.obj") << v << inward;
  const prism::Scene s = parse(R"(
    {"type": "mesh", "file": "outward.obj", "material": "m"},
    {"type": "mesh", "file": "inward.obj", "center": [5, 0, 0], "material": "m"})",
                               dir);
  EXPECT_EQ(prism::containingObject(s, {0.2f, 0.3f, -0.1f}, 0.0), 0);
  EXPECT_EQ(prism::containingObject(s, {5.2f, 0.3f, -0.1f}, 0.0), -1);
}
