// Fault injection for the runtime-fault tests (tests/cli/run_fault_test.sh, tests/cli/run_view_test.sh):
// a shared library put in front of the Vulkan loader with LD_PRELOAD. It defines the loader's
// exported vkQueueSubmit2, vkWaitForFences, vkDeviceWaitIdle, vkAcquireNextImageKHR and
// vkQueuePresentKHR (prism calls these exported entry points), forwards each call to the loader
// (dlsym RTLD_NEXT) and, where PRISM_VK_FAULT says so, returns an error instead:
//
//   PRISM_VK_FAULT=CALL:RESULT@N[+][,CALL:RESULT@N[+]...]
//     CALL    submit | wait | acquire | present
//     RESULT  device_lost | out_of_date | suboptimal | surface_lost | out_of_device_memory
//     N       the N-th call of that entry point (1-based); "+": that call and every later one
//
// As a driver would: a failed submit or acquire does nothing (no semaphore or fence is signalled);
// a present still presents and reports the result (the window changed just after it); suboptimal
// calls through and reports VK_SUBOPTIMAL_KHR. A lost device stays lost: after an injected
// device_lost every submit, fence wait and device wait returns VK_ERROR_DEVICE_LOST (waits first
// wait for the real work, so nothing that the application then destroys is still in use, and
// nothing hangs on a fence that was never submitted).
//
// PRISM_VK_FAULT_LOG=FILE appends one line per injected fault (the tests check that it fired).
#include <dlfcn.h>
#include <vulkan/vulkan.h>

#include "next_symbol.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace {

enum Call { kSubmit, kWait, kAcquire, kPresent, kCalls };
const char* const kCallNames[kCalls] = {"submit", "wait", "acquire", "present"};

struct Fault {
  Call call;
  VkResult result;
  long n;
  bool onward;
};

struct Rules {
  std::vector<Fault> faults;
  std::atomic<long> count[kCalls] = {};
  std::atomic<bool> lost{false};
};

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "vk_fault: PRISM_VK_FAULT: %s\n", why.c_str());
  std::exit(3);
}

VkResult parseResult(const std::string& s) {
  if (s == "device_lost") return VK_ERROR_DEVICE_LOST;
  if (s == "out_of_date") return VK_ERROR_OUT_OF_DATE_KHR;
  if (s == "suboptimal") return VK_SUBOPTIMAL_KHR;
  if (s == "surface_lost") return VK_ERROR_SURFACE_LOST_KHR;
  if (s == "out_of_device_memory") return VK_ERROR_OUT_OF_DEVICE_MEMORY;
  die("unknown result '" + s + "'");
}

Rules& rules() {
  static Rules* r = [] {
    auto* rules = new Rules;  // never destroyed: calls may come from static destructors
    const char* spec = std::getenv("PRISM_VK_FAULT");
    std::string all = spec ? spec : "";
    size_t pos = 0;
    while (pos < all.size()) {
      size_t end = all.find(',', pos);
      if (end == std::string::npos) end = all.size();
      const std::string item = all.substr(pos, end - pos);
      pos = end + 1;
      const size_t colon = item.find(':'), at = item.find('@');
      if (colon == std::string::npos || at == std::string::npos || at < colon) die("bad item '" + item + "'");
      Fault f{};
      const std::string call = item.substr(0, colon);
      int c = 0;
      while (c < kCalls && call != kCallNames[c]) ++c;
      if (c == kCalls) die("unknown call '" + call + "'");
      f.call = Call(c);
      f.result = parseResult(item.substr(colon + 1, at - colon - 1));
      std::string n = item.substr(at + 1);
      f.onward = !n.empty() && n.back() == '+';
      if (f.onward) n.pop_back();
      char* tail = nullptr;
      f.n = std::strtol(n.c_str(), &tail, 10);
      if (n.empty() || *tail || f.n < 1) die("bad call number in '" + item + "'");
      rules->faults.push_back(f);
    }
    return rules;
  }();
  return *r;
}

void logFault(Call call, long n, VkResult result) {
  const char* path = std::getenv("PRISM_VK_FAULT_LOG");
  if (!path) return;
  static std::mutex m;
  std::lock_guard lock(m);
  if (FILE* f = std::fopen(path, "a")) {
    std::fprintf(f, "%s #%ld -> %d\n", kCallNames[call], n, int(result));
    std::fclose(f);
  }
}

// The result to inject for this call of `call`, or VK_SUCCESS.
VkResult injected(Call call) {
  Rules& r = rules();
  const long n = ++r.count[call];
  for (const Fault& f : r.faults) {
    if (f.call != call || !(n == f.n || (f.onward && n > f.n))) continue;
    if (f.result == VK_ERROR_DEVICE_LOST) r.lost = true;
    logFault(call, n, f.result);
    return f.result;
  }
  return VK_SUCCESS;
}

template <class F>
F real(const char* name) {
  return prism::test::nextSymbol<F>(name, "vk_fault");
}

}  // namespace

extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkQueueSubmit2(VkQueue q, uint32_t n, const VkSubmitInfo2* s, VkFence f) {
  static auto next = real<PFN_vkQueueSubmit2>("vkQueueSubmit2");
  const VkResult fault = injected(kSubmit);
  if (rules().lost) return VK_ERROR_DEVICE_LOST;
  if (fault != VK_SUCCESS && fault != VK_SUBOPTIMAL_KHR) return fault;
  return next(q, n, s, f);
}

extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkDeviceWaitIdle(VkDevice d) {
  static auto next = real<PFN_vkDeviceWaitIdle>("vkDeviceWaitIdle");
  const VkResult r = next(d);
  return rules().lost ? VK_ERROR_DEVICE_LOST : r;
}

extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkWaitForFences(VkDevice d, uint32_t n, const VkFence* fences, VkBool32 all,
                                                          uint64_t timeout) {
  static auto next = real<PFN_vkWaitForFences>("vkWaitForFences");
  const VkResult fault = injected(kWait);
  if (rules().lost) {
    vkDeviceWaitIdle(d);  // the real work is done; a fence whose submit failed is never waited on
    return VK_ERROR_DEVICE_LOST;
  }
  const VkResult r = next(d, n, fences, all, timeout);
  return fault != VK_SUCCESS && fault != VK_SUBOPTIMAL_KHR ? fault : r;
}

extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkAcquireNextImageKHR(VkDevice d, VkSwapchainKHR sc, uint64_t timeout,
                                                                VkSemaphore sem, VkFence f, uint32_t* index) {
  static auto next = real<PFN_vkAcquireNextImageKHR>("vkAcquireNextImageKHR");
  const VkResult fault = injected(kAcquire);
  if (rules().lost) return VK_ERROR_DEVICE_LOST;
  if (fault != VK_SUCCESS && fault != VK_SUBOPTIMAL_KHR) return fault;  // nothing acquired, nothing signalled
  const VkResult r = next(d, sc, timeout, sem, f, index);
  return fault == VK_SUBOPTIMAL_KHR && r == VK_SUCCESS ? VK_SUBOPTIMAL_KHR : r;
}

extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkQueuePresentKHR(VkQueue q, const VkPresentInfoKHR* info) {
  static auto next = real<PFN_vkQueuePresentKHR>("vkQueuePresentKHR");
  const VkResult fault = injected(kPresent);
  if (rules().lost) return VK_ERROR_DEVICE_LOST;
  const VkResult r = next(q, info);  // presented; the window changed just after
  return fault != VK_SUCCESS && r >= 0 ? fault : r;
}
