// Every input under tests/fuzz-corpus/<target>/ replayed through the fuzz target it was found by
// (fuzz/targets.h): the target must return (a clean load, or a prism::Error), never throw
// anything else. Under scripts/sanitize.sh the same replay runs with ASan, UBSan and LeakSanitizer.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <vector>

#include "io/image_io.h"
#include "targets.h"

namespace fs = std::filesystem;

namespace {

void replay(const char* target, void (*run)(std::span<const uint8_t>)) {
  const uint64_t limit = prism::maxImagePixels();
  prism::fuzz::setup(fs::path(PRISM_BAD_DIR) / "scenes");
  size_t files = 0;
  const fs::path dir = fs::path(PRISM_FUZZ_CORPUS_DIR) / target;
  // A replay of nothing would pass whatever the code does: the folder must exist and hold inputs.
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " does not exist: nothing to replay";
  {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      ++files;
      std::ifstream in(entry.path(), std::ios::binary);
      std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(entry.path().string());
      try {
        run(bytes);
      } catch (const std::exception& e) {
        ADD_FAILURE() << "threw something other than prism::Error: " << e.what();
      } catch (...) {
        ADD_FAILURE() << "threw a non-exception";
      }
    }
  }
  prism::setMaxImagePixels(limit);
  ::testing::Test::RecordProperty("inputs", int(files));
  EXPECT_GT(files, 0u) << dir << " holds no inputs: nothing was replayed";
}

}  // namespace

TEST(FuzzRegressions, Scene) { replay("scene", prism::fuzz::scene); }
TEST(FuzzRegressions, Image) { replay("image", prism::fuzz::image); }
TEST(FuzzRegressions, Mesh) { replay("mesh", prism::fuzz::mesh); }

// The targets themselves on a few fixed inputs (so they are exercised even with an empty corpus).
TEST(FuzzRegressions, TargetsRunOnTrivialInputs) {
  prism::fuzz::setup(fs::path(PRISM_BAD_DIR) / "scenes");
  const uint8_t empty[1] = {0};
  for (auto* run : {prism::fuzz::scene, prism::fuzz::image, prism::fuzz::mesh}) {
    EXPECT_NO_THROW(run(std::span<const uint8_t>(empty, 0)));
    EXPECT_NO_THROW(run(std::span<const uint8_t>(empty, 1)));
  }
  const std::string scene = R"({"environment": {"color": [1, 1, 1]}, "materials": {"m": {}},
    "objects": [{"type": "mesh", "file": "../meshes/degenerate_some.obj", "material": "m"}]})";
  EXPECT_NO_THROW(prism::fuzz::scene({reinterpret_cast<const uint8_t*>(scene.data()), scene.size()}));
  prism::setMaxImagePixels(uint64_t(1) << 27);
}
