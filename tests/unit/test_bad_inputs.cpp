// The bad-input corpus (tests/bad/cases.txt) straight through the loaders: every case is one
// test (BadInputs/Case.Loader/<input>). An error case must throw prism::Error, and nothing else,
// with the expected fragment and the file's name in the message; a warn or ok case must load.
// The same cases run through `prism capture` in tests/cli/run_bad_inputs.sh.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "io/cube_exr.h"
#include "io/environment_io.h"
#include "io/image_io.h"
#include "io/paths.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "base/error.h"

namespace fs = std::filesystem;

namespace {

const fs::path kBad = PRISM_BAD_DIR;

struct BadCase {
  std::string expect, kind, input, fragment;
  size_t line = 0;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.expect << " | " << c.kind << " | " << c.input; }

std::string trim(std::string s) {
  const char* ws = " \t\r\n";
  s.erase(0, s.find_first_not_of(ws));
  s.erase(s.find_last_not_of(ws) + 1);
  return s;
}

std::vector<BadCase> readCases() {
  std::vector<BadCase> cases;
  std::ifstream in(kBad / "cases.txt");
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    BadCase c;
    c.line = n;
    std::vector<std::string> fields;
    std::istringstream s(line);
    for (std::string f; std::getline(s, f, '|');) fields.push_back(trim(f));
    if (fields.size() < 3) {
      c.expect = "malformed";
      c.input = line;
    } else {
      c.expect = fields[0], c.kind = fields[1], c.input = fields[2];
      // The fragment may itself hold a '|'? It does not; but keep everything after the third.
      for (size_t i = 3; i < fields.size(); ++i) c.fragment += (i > 3 ? "|" : "") + fields[i];
    }
    cases.push_back(c);
  }
  return cases;
}

std::vector<fs::path> splitFaces(const std::string& list) {
  std::vector<fs::path> out;
  std::istringstream s(list);
  for (std::string f; std::getline(s, f, ',');) out.push_back(kBad / trim(f));
  return out;
}

std::string testName(const testing::TestParamInfo<BadCase>& info) {
  std::string name = info.param.kind + "_" + info.param.input.substr(0, 60) + "_line" + std::to_string(info.param.line);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

// Runs the loader the case names; for warn cases, returns what it reported (the warning's words).
std::string load(const BadCase& c) {
  if (c.kind == "scene") {
    prism::Scene s = prism::loadScene(kBad / c.input);
    // The device limit (error-gpu): only the device knows it; here, a device whose cubes stop at 16384.
    if (c.expect == "error-gpu") prism::checkDeviceLimits(s, 16384);
    return "";
  }
  if (c.kind == "gltf") {
    const prism::Scene s = prism::loadGltfScene(kBad / c.input, {prism::defaultGltfEnvironment(), {}});
    for (const prism::TextureImage& t : s.images) (void)prism::decodeImage(t.encoded, t.extension, t.name);
    return "";
  }
  if (c.kind == "env") {
    prism::EnvironmentCube env = prism::loadEnvironmentFile(kBad / c.input);
    if (env.nonFinite == 0 && env.negative == 0) return "";
    return std::to_string(env.nonFinite) + " non-finite and " + std::to_string(env.negative) + " negative texels";
  }
  if (c.kind == "faces") {
    std::vector<fs::path> list = splitFaces(c.input);
    if (list.size() != 6) throw std::runtime_error("faces needs six paths");
    std::array<fs::path, 6> faces;
    std::copy(list.begin(), list.end(), faces.begin());
    prism::EnvironmentCube env = prism::loadEnvironmentFaces(faces);
    return env.nonFinite ? std::to_string(env.nonFinite) + " non-finite" : "";
  }
  if (c.kind == "mesh") {
    const fs::path file = kBad / c.input;
    prism::MeshStats stats;
    std::string ext = file.extension().string();
    if (ext == ".gltf" || ext == ".glb") prism::loadGltf(file, &stats);
    else prism::loadObj(file, &stats);
    return stats.degenerateDropped ? "dropped " + std::to_string(stats.degenerateDropped) + " degenerate" : "";
  }
  throw std::runtime_error("unknown kind '" + c.kind + "'");
}

class BadInputs : public testing::TestWithParam<BadCase> {};

}  // namespace

TEST_P(BadInputs, Loader) {
  const BadCase& c = GetParam();
  SCOPED_TRACE("tests/bad/cases.txt line " + std::to_string(c.line) + ": " + c.input);
  ASSERT_NE(c.expect, "malformed") << "a case needs: expect | kind | input | fragment";
  std::string reported;
  try {
    reported = load(c);
  } catch (const prism::Error& e) {
    const std::string msg = e.what();
    if (c.expect != "error" && c.expect != "error-gpu") FAIL() << "expected the file to load, got: " << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << "'" << c.fragment << "' not in: " << msg;
    if (c.kind != "faces") {
      EXPECT_NE(msg.find(fs::path(c.input).filename().string()), std::string::npos) << "the message does not name the file: " << msg;
    }
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    for (unsigned char ch : msg) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << "a raw byte " << int(ch) << " in: " << msg;
    return;
  } catch (const std::exception& e) {
    FAIL() << "threw something other than prism::Error: " << e.what();
  }
  ASSERT_TRUE(c.expect == "warn" || c.expect == "ok") << "loaded without an error";
  if (c.expect == "ok") {
    EXPECT_EQ(reported, "") << "expected a clean load";
  }
  // The warning prism prints is built from these counts: the fragment must contain them.
  if (c.expect == "warn") {
    EXPECT_FALSE(reported.empty()) << "nothing to warn about";
    EXPECT_NE(c.fragment.find(reported), std::string::npos) << "'" << reported << "' not in the fragment '" << c.fragment << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(Case, BadInputs, testing::ValuesIn(readCases()), testName);

TEST(BadInputsCorpus, HasCases) { EXPECT_GE(readCases().size(), 80u); }

TEST(BadInputsCorpus, SceneFileErrors) {
  auto message = [](const fs::path& p) {
    try {
      prism::loadScene(p);
    } catch (const prism::Error& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  EXPECT_NE(message(kBad / "scenes" / "no_such.json").find("no_such.json: no such scene file"), std::string::npos);
  EXPECT_NE(message(kBad / "scenes").find("scenes: is a directory, not a scene file"), std::string::npos);
}

// The non-finite texels of a lat-long are counted once each, as source texels (not once per cube
// texel they would reach through the resampling), and do not darken their neighbours.
TEST(BadInputsCorpus, NonFiniteTexelsAreCountedOnceAndSetToZero) {
  prism::EnvironmentCube env = prism::loadEnvironmentFile(kBad / "images" / "nonfinite.exr");
  EXPECT_EQ(env.nonFinite, 3u);
  EXPECT_EQ(env.negative, 1u);
  for (const auto& face : env.cube.faces)
    for (size_t i = 0; i < face.pixels.size(); ++i) {
      ASSERT_TRUE(std::isfinite(face.pixels[i]));
      ASSERT_GE(face.pixels[i], 0.0f);
      if (i % 4 != 3) {
        ASSERT_LE(face.pixels[i], 0.5f + 1e-6f);
      }
    }
}

// A header promising more pixels than the limit is refused before anything is allocated; the
// limit can be lowered (the fuzzers do) and restored.
TEST(BadInputsCorpus, ImagePixelLimit) {
  const uint64_t saved = prism::maxImagePixels();
  EXPECT_EQ(saved, uint64_t(1) << 27);
  prism::setMaxImagePixels(100);
  try {
    prism::readImage(kBad / "images" / "latlong_ok.hdr");  // 16 x 8 = 128 pixels
    ADD_FAILURE() << "read an image over the limit";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("latlong_ok.hdr: image is 16 x 8 with 3 channels, more than the 100 RGBA pixels"),
              std::string::npos)
        << e.what();
  }
  prism::setMaxImagePixels(saved);
  EXPECT_EQ(prism::readImage(kBad / "images" / "latlong_ok.hdr").width, 16u);
}

// Values read in the file's own type and converted here equal what they were written as.
TEST(BadInputsCorpus, PixelsConvertFromEachStoredType) {
  prism::ImageData png = prism::readImage(kBad / "images" / "face_8.png");  // (200, 100, 50) / 255
  EXPECT_TRUE(png.displayEncoded);
  EXPECT_FLOAT_EQ(png.at(3, 3, 0), 200.0f / 255.0f);
  EXPECT_FLOAT_EQ(png.at(3, 3, 2), 50.0f / 255.0f);
  EXPECT_FLOAT_EQ(png.at(3, 3, 3), 1.0f);
  prism::ImageData hdr = prism::readImage(kBad / "images" / "latlong_ok.hdr");  // RGBE (128, 128, 128, 128)
  EXPECT_FALSE(hdr.displayEncoded);
  EXPECT_FLOAT_EQ(hdr.at(5, 2, 1), 0.5f);
  prism::ImageData exr = prism::readImage(kBad / "images" / "nonfinite.exr");  // half 0.5, R(4, 4) = -2
  EXPECT_FLOAT_EQ(exr.at(0, 0, 0), 0.5f);
  EXPECT_FLOAT_EQ(exr.at(4, 4, 0), -2.0f);
  EXPECT_TRUE(std::isnan(exr.at(1, 1, 0)));
}

// Every file of the corpus through every loader, whatever it is: each either loads or throws
// prism::Error, never anything else (an image as a scene, a scene as a mesh, ...).
TEST(BadInputsCorpus, AnyFileThroughAnyLoaderThrowsOnlyPrismErrors) {
  std::vector<std::pair<const char*, std::function<void(const fs::path&)>>> loaders = {
      {"loadScene", [](const fs::path& p) { prism::loadScene(p); }},
      {"readImage", [](const fs::path& p) { prism::readImage(p); }},
      {"loadEnvironmentFile", [](const fs::path& p) { prism::loadEnvironmentFile(p); }},
      {"readCubeExr", [](const fs::path& p) { prism::readCubeExr(p); }},
      {"loadObj", [](const fs::path& p) { prism::loadObj(p); }},
      {"loadGltf", [](const fs::path& p) { prism::loadGltf(p); }},
  };
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kBad)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    for (const auto& [name, load] : loaders) {
      try {
        load(entry.path());
      } catch (const prism::Error&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << "(" << entry.path() << ") threw " << e.what();
      }
    }
  }
  EXPECT_GT(files, 60u);
}
