// libFuzzer entry point: prism::fuzz::scene (targets.h) on each input. Built by scripts/fuzz.sh.
#include "targets.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  prism::fuzz::setup(PRISM_FUZZ_SCENE_BASE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prism::fuzz::scene({data, size});
  return 0;
}
