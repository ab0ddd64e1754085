// The scene parser: valid files parse, every mistake is one message naming the file and field.
#include <gtest/gtest.h>

#include "scene/scene.h"
#include "base/error.h"

namespace {

const std::filesystem::path kData = PRISM_TEST_DATA;

prism::Scene parse(const std::string& json) { return prism::parseScene(json, "test.json", kData); }

// Expects parsing to fail with a message containing every fragment.
void expectError(const std::string& json, std::initializer_list<const char*> fragments) {
  try {
    parse(json);
    ADD_FAILURE() << "parsed without error: " << json;
  } catch (const prism::Error& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.rfind("test.json: ", 0), 0u) << msg;
    for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

const char* kMinimal = R"({"environment": {"color": [0.5, 0.5, 0.5]}})";

}  // namespace

TEST(Scene, MinimalSceneHasDefaults) {
  prism::Scene s = parse(kMinimal);
  EXPECT_TRUE(s.environment.file.empty());
  EXPECT_EQ(s.environment.color, glm::vec3(0.5f));
  EXPECT_EQ(s.probe.size, 128u);
  EXPECT_TRUE(s.objects.empty());
}

TEST(Scene, FullSceneParses) {
  prism::Scene s = parse(R"({
    "camera": {"position": [0, 1, 5], "target": [0, 0, 0], "fovY": 50, "exposure": 2},
    "environment": {"file": "tiny_latlong.exr", "intensity": 0.5},
    "materials": {"m": {"baseColor": [1, 0, 0], "metallic": 1, "roughness": 0.25, "ior": 1.33,
                        "transmission": 0.5, "emissive": [0, 0, 2]}},
    "objects": [{"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "material": "m", "hero": true,
                 "animation": {"orbit": {"center": [0, 0, 0], "axis": [0, 1, 0], "period": 2}}}],
    "lights": [{"type": "directional", "direction": [0, -2, 0], "intensity": 3},
               {"type": "point", "position": [0, 3, 0], "color": [1, 0.5, 0.25]}],
    "probe": {"position": [0, 1, 0], "size": 64}
  })");
  EXPECT_EQ(s.environment.file, kData / "tiny_latlong.exr");  // relative to the scene, not the cwd
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_FLOAT_EQ(s.materials[0].ior, 1.33f);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_TRUE(s.objects[0].hero);
  ASSERT_TRUE(s.objects[0].orbit.has_value());
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_FLOAT_EQ(glm::length(s.lights[0].direction), 1.0f);
  EXPECT_EQ(s.probe.size, 64u);
  EXPECT_EQ(prism::probePosition(s, 0.0), glm::vec3(0, 1, 0));
}

TEST(Scene, OrbitMovesTheCenterAroundTheAxis) {
  prism::Scene s = parse(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}},
    "objects": [{"type": "sphere", "center": [2, 0, 0], "material": "m",
                 "animation": {"orbit": {"axis": [0, 1, 0], "period": 4}}}]})");
  const prism::Object& o = s.objects[0];
  glm::vec3 quarter = prism::objectCenter(o, 1.0);  // a quarter turn about +Y takes +X to -Z
  EXPECT_NEAR(quarter.x, 0.0f, 1e-5f);
  EXPECT_NEAR(quarter.z, -2.0f, 1e-5f);
  glm::vec3 full = prism::objectCenter(o, 4.0);
  EXPECT_NEAR(full.x, 2.0f, 1e-5f);
}

TEST(Scene, ProbeDefaultsToTheHeroCenter) {
  prism::Scene s = parse(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}},
    "objects": [{"type": "sphere", "center": [1, 2, 3], "material": "m", "hero": true}]})");
  EXPECT_EQ(prism::probePosition(s, 0.0), glm::vec3(1, 2, 3));
}

TEST(Scene, SyntaxErrorsGiveTheLine) { expectError("{\n  \"environment\": {\n  oops\n}", {"invalid JSON", "line 3"}); }

TEST(Scene, UnknownFieldsAreErrors) {
  expectError(R"({"environment": {"color": [0, 0, 0]}, "colour": 1})", {"colour: unknown field"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {"roughnes": 0.2}}})",
              {"materials.m.roughnes: unknown field"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}},
                  "objects": [{"type": "sphere", "material": "m", "animation": {"wobble": {}}}]})",
              {"objects[0].animation.wobble: unknown field"});
}

TEST(Scene, WrongTypesAreErrors) {
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {"roughness": "high"}}})",
              {"materials.m.roughness: must be a number"});
  expectError(R"({"environment": {"color": [0, 0]}})", {"environment.color: must be an array of 3 numbers"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "objects": {}})", {"objects: must be an array"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "probe": {"size": 12.5}})", {"probe.size: must be an integer"});
}

TEST(Scene, OutOfRangeValuesAreErrors) {
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {"roughness": 2}}})",
              {"materials.m.roughness", "out of range"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {"ior": -1.5}}})",
              {"materials.m.ior", "out of range"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "probe": {"size": 0}})", {"probe.size", "out of range"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "camera": {"up": [0, 0, 0]}})", {"camera.up", "zero vector"});
}

TEST(Scene, ReferencesMustResolve) {
  expectError(R"({"environment": {"file": "no_such.hdr"}})", {"environment.file", "no_such.hdr", "does not exist"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "objects": [{"type": "sphere", "material": "nope"}]})",
              {"objects[0].material: unknown material 'nope'"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}}, "objects": [{"type": "cone", "material": "m"}]})",
              {"objects[0].type: unknown object type 'cone'"});
  expectError(R"({})", {"environment: is required"});
  expectError(R"({"environment": {"color": [0, 0, 0], "file": "x.hdr"}})", {"exactly one of"});
}

TEST(Scene, AtMostOneHero) {
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}},
    "objects": [{"type": "sphere", "material": "m", "hero": true}, {"type": "sphere", "material": "m", "hero": true}]})",
              {"at most one object may be the hero"});
}

TEST(Scene, LoadSceneNamesAMissingFile) {
  try {
    prism::loadScene(kData / "does_not_exist.json");
    FAIL();
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.json: no such scene file"), std::string::npos);
  }
}

TEST(Scene, ShippedScenesParse) {
  size_t scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(PRISM_TEST_DATA) / ".." / ".." / "assets" / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(prism::loadScene(entry.path()));
    ++scenes;
  }
  EXPECT_GE(scenes, 5u) << "the five demo scenes (README) were not all found";
}

TEST(Scene, VolumeDispersionProbeLevelsAndUpdatePolicy) {
  prism::Scene s = parse(R"({"environment": {"color": [0, 0, 0]},
    "materials": {"g": {"ior": 1.52, "transmission": 1, "thickness": 0.2, "attenuationColor": [0.9, 0.5, 0.4],
                        "attenuationDistance": 0.5, "dispersion": 0.33}, "plain": {}},
    "probe": {"size": 64, "levels": 5, "update": "onChange"}})");
  EXPECT_FLOAT_EQ(s.materials[0].thickness, 0.2f);
  EXPECT_FLOAT_EQ(s.materials[0].attenuationDistance, 0.5f);
  EXPECT_FLOAT_EQ(s.materials[0].dispersion, 0.33f);
  EXPECT_EQ(s.materials[0].attenuationColor, glm::vec3(0.9f, 0.5f, 0.4f));
  EXPECT_TRUE(std::isinf(s.materials[1].attenuationDistance));  // absent: no attenuation
  EXPECT_EQ(s.probe.levels, 5u);
  EXPECT_EQ(s.probe.update, prism::ProbeSettings::Update::OnChange);
  expectError(R"({"environment": {"color": [0, 0, 0]}, "probe": {"size": 64, "levels": 8}})", {"probe.levels", "out of range [1, 7]"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "probe": {"update": "sometimes"}})", {"probe.update", "sometimes"});
  expectError(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {"attenuationDistance": 0}}})",
              {"materials.m.attenuationDistance", "out of range"});
  expectError(R"({"environment": {"faces": ["a.png"]}})", {"environment.faces", "six image files"});
  expectError(R"({"environment": {"faces": ["a", "b", "c", "d", "e", "f"]}})", {"environment.faces[0]", "does not exist"});
}
