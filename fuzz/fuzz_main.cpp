// libFuzzer entry point, built once per target by fuzz/CMakeLists.txt: PRISM_FUZZ_TARGET names the
// function of targets.h (scene, image or mesh) that each input goes to. Built by scripts/fuzz.sh.
#include "targets.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  prism::fuzz::setup(PRISM_FUZZ_SCENE_BASE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prism::fuzz::PRISM_FUZZ_TARGET({data, size});
  return 0;
}
