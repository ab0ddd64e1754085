// For the tests that put their own definitions of Vulkan loader entry points in front of the loader
// (tests/gpu/test_soak.cpp counts objects, tests/fault/vk_fault.cpp injects faults): the loader's
// own function of that name (dlsym RTLD_NEXT), or an abort naming it.
#pragma once
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace prism::test {

template <class F>
F nextSymbol(const char* name, const char* who) {
  static std::mutex m;
  std::lock_guard lock(m);
  void* f = dlsym(RTLD_NEXT, name);
  if (!f) {
    std::fprintf(stderr, "%s: cannot find %s in the Vulkan loader\n", who, name);
    std::abort();
  }
  return reinterpret_cast<F>(f);
}

}  // namespace prism::test
