// Soak: thousands of frames of an animated scene whose probe is rendered and prefiltered every
// frame, with validation and synchronization validation on. After a warm-up nothing may grow:
// not the process's resident memory (VmRSS, within a small tolerance), not the number of live
// Vulkan objects, not the device memory allocated; and no validation error may occur.
//
// Vulkan objects are counted here, independently of the engine's own bookkeeping: this executable
// defines the loader's exported create/destroy entry points itself (the engine, a static library
// linked into it, binds to these definitions), counts each call and forwards it to the loader's
// function (dlsym RTLD_NEXT). Every object prism creates goes through these entry points.
//
// PRISM_SOAK_FRAMES overrides the frame count (default 2000).
#include <dlfcn.h>
#include <sys/mman.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "fault/next_symbol.h"
#include "frame/renderer.h"
#include "scene/scene.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace {

std::atomic<long> gLive[16];
std::mutex gMemoryMutex;
std::map<VkDeviceMemory, VkDeviceSize> gMemory;  // live allocations and their sizes

enum Kind { kBuffer, kImage, kView, kMemory, kSampler, kShader, kPipeline, kPipelineLayout, kSetLayout, kPool,
            kCommandBuffer, kFence, kSemaphore, kQueryPool, kKinds };
const char* kNames[kKinds] = {"buffers", "images", "image views", "memory allocations", "samplers", "shader modules",
                              "pipelines", "pipeline layouts", "set layouts", "command pools", "command buffers",
                              "fences", "semaphores", "query pools"};

template <class F>
F real(const char* name) {
  return prism::test::nextSymbol<F>(name, "soak");
}

}  // namespace

// One create/destroy pair per object type: the count goes up when creation succeeds and down when
// a non-null handle is destroyed.
#define PRISM_COUNT_CREATE(Type, Kind, CreateInfo)                                                                  \
  extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkCreate##Type(VkDevice d, const CreateInfo* ci,                        \
                                                           const VkAllocationCallbacks* a, Vk##Type* out) {         \
    static auto f = real<PFN_vkCreate##Type>("vkCreate" #Type);                                                   \
    VkResult r = f(d, ci, a, out);                                                                                  \
    if (r == VK_SUCCESS) ++gLive[Kind];                                                                             \
    return r;                                                                                                       \
  }                                                                                                                 \
  extern "C" VKAPI_ATTR void VKAPI_CALL vkDestroy##Type(VkDevice d, Vk##Type h, const VkAllocationCallbacks* a) {  \
    static auto f = real<PFN_vkDestroy##Type>("vkDestroy" #Type);                                                 \
    if (h != VK_NULL_HANDLE) --gLive[Kind];                                                                         \
    f(d, h, a);                                                                                                     \
  }

PRISM_COUNT_CREATE(Buffer, kBuffer, VkBufferCreateInfo)
PRISM_COUNT_CREATE(Image, kImage, VkImageCreateInfo)
PRISM_COUNT_CREATE(ImageView, kView, VkImageViewCreateInfo)
PRISM_COUNT_CREATE(Sampler, kSampler, VkSamplerCreateInfo)
PRISM_COUNT_CREATE(ShaderModule, kShader, VkShaderModuleCreateInfo)
PRISM_COUNT_CREATE(PipelineLayout, kPipelineLayout, VkPipelineLayoutCreateInfo)
PRISM_COUNT_CREATE(DescriptorSetLayout, kSetLayout, VkDescriptorSetLayoutCreateInfo)
PRISM_COUNT_CREATE(Fence, kFence, VkFenceCreateInfo)
PRISM_COUNT_CREATE(Semaphore, kSemaphore, VkSemaphoreCreateInfo)
PRISM_COUNT_CREATE(QueryPool, kQueryPool, VkQueryPoolCreateInfo)

extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkCreateComputePipelines(VkDevice d, VkPipelineCache c, uint32_t n,
                                                                   const VkComputePipelineCreateInfo* ci,
                                                                   const VkAllocationCallbacks* a, VkPipeline* out) {
  static auto f = real<PFN_vkCreateComputePipelines>("vkCreateComputePipelines");
  VkResult r = f(d, c, n, ci, a, out);
  if (r == VK_SUCCESS) gLive[kPipeline] += n;
  return r;
}
extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkCreateGraphicsPipelines(VkDevice d, VkPipelineCache c, uint32_t n,
                                                                    const VkGraphicsPipelineCreateInfo* ci,
                                                                    const VkAllocationCallbacks* a, VkPipeline* out) {
  static auto f = real<PFN_vkCreateGraphicsPipelines>("vkCreateGraphicsPipelines");
  VkResult r = f(d, c, n, ci, a, out);
  if (r == VK_SUCCESS) gLive[kPipeline] += n;
  return r;
}
extern "C" VKAPI_ATTR void VKAPI_CALL vkDestroyPipeline(VkDevice d, VkPipeline h, const VkAllocationCallbacks* a) {
  static auto f = real<PFN_vkDestroyPipeline>("vkDestroyPipeline");
  if (h != VK_NULL_HANDLE) --gLive[kPipeline];
  f(d, h, a);
}
extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkAllocateMemory(VkDevice d, const VkMemoryAllocateInfo* ai,
                                                           const VkAllocationCallbacks* a, VkDeviceMemory* out) {
  static auto f = real<PFN_vkAllocateMemory>("vkAllocateMemory");
  VkResult r = f(d, ai, a, out);
  if (r == VK_SUCCESS) {
    ++gLive[kMemory];
    std::lock_guard lock(gMemoryMutex);
    gMemory[*out] = ai->allocationSize;
  }
  return r;
}
extern "C" VKAPI_ATTR void VKAPI_CALL vkFreeMemory(VkDevice d, VkDeviceMemory h, const VkAllocationCallbacks* a) {
  static auto f = real<PFN_vkFreeMemory>("vkFreeMemory");
  if (h != VK_NULL_HANDLE) {
    --gLive[kMemory];
    std::lock_guard lock(gMemoryMutex);
    gMemory.erase(h);
  }
  f(d, h, a);
}
// Command buffers die with their pool (or vkFreeCommandBuffers): counted per pool.
std::mutex gPoolMutex;
std::map<VkCommandPool, long> gPoolBuffers;
extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkCreateCommandPool(VkDevice d, const VkCommandPoolCreateInfo* ci,
                                                              const VkAllocationCallbacks* a, VkCommandPool* out) {
  static auto f = real<PFN_vkCreateCommandPool>("vkCreateCommandPool");
  VkResult r = f(d, ci, a, out);
  if (r == VK_SUCCESS) ++gLive[kPool];
  return r;
}
extern "C" VKAPI_ATTR void VKAPI_CALL vkDestroyCommandPool(VkDevice d, VkCommandPool h, const VkAllocationCallbacks* a) {
  static auto f = real<PFN_vkDestroyCommandPool>("vkDestroyCommandPool");
  if (h != VK_NULL_HANDLE) {
    --gLive[kPool];
    std::lock_guard lock(gPoolMutex);
    gLive[kCommandBuffer] -= gPoolBuffers[h];
    gPoolBuffers.erase(h);
  }
  f(d, h, a);
}
extern "C" VKAPI_ATTR VkResult VKAPI_CALL vkAllocateCommandBuffers(VkDevice d, const VkCommandBufferAllocateInfo* ai,
                                                                   VkCommandBuffer* out) {
  static auto f = real<PFN_vkAllocateCommandBuffers>("vkAllocateCommandBuffers");
  VkResult r = f(d, ai, out);
  if (r == VK_SUCCESS) {
    gLive[kCommandBuffer] += ai->commandBufferCount;
    std::lock_guard lock(gPoolMutex);
    gPoolBuffers[ai->commandPool] += ai->commandBufferCount;
  }
  return r;
}
extern "C" VKAPI_ATTR void VKAPI_CALL vkFreeCommandBuffers(VkDevice d, VkCommandPool pool, uint32_t n,
                                                           const VkCommandBuffer* buffers) {
  static auto f = real<PFN_vkFreeCommandBuffers>("vkFreeCommandBuffers");
  long freed = 0;
  for (uint32_t i = 0; i < n; ++i) freed += buffers[i] != VK_NULL_HANDLE;
  gLive[kCommandBuffer] -= freed;
  {
    std::lock_guard lock(gPoolMutex);
    gPoolBuffers[pool] -= freed;
  }
  f(d, pool, n, buffers);
}

namespace {

struct Census {
  long live[kKinds] = {};
  VkDeviceSize memoryBytes = 0;
  long total() const {
    long t = 0;
    for (int k = 0; k < kKinds; ++k) t += live[k];
    return t;
  }
  std::string diff(const Census& before) const {
    std::string s;
    for (int k = 0; k < kKinds; ++k)
      if (live[k] != before.live[k])
        s += std::string(" ") + kNames[k] + " " + std::to_string(before.live[k]) + " -> " + std::to_string(live[k]) + ";";
    if (memoryBytes != before.memoryBytes)
      s += " device memory " + std::to_string(before.memoryBytes) + " -> " + std::to_string(memoryBytes) + " bytes;";
    return s;
  }
};

Census census() {
  Census c;
  for (int k = 0; k < kKinds; ++k) c.live[k] = gLive[k].load();
  std::lock_guard lock(gMemoryMutex);
  for (const auto& [mem, size] : gMemory) c.memoryBytes += size;
  return c;
}

long rssKiB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long value = -1;
  while (in >> key) {
    if (key == "VmRSS:") {
      in >> value;
      return value;
    }
    in.ignore(1 << 12, '\n');
  }
  return value;
}

// Everything that changes per frame: orbiting, spinning and keyframed objects of every shape (a
// mesh, a torus), materials that need every prefiltered level and the irradiance, a probe at the
// hero that is rendered and prefiltered every frame.
const char* kSoakScene = R"({
  "camera": {"position": [0, 1, 5], "target": [0, 0, 0], "fovY": 50},
  "environment": {"file": "tiny_latlong.exr", "intensity": 1.5},
  "materials": {
    "glass": {"ior": 1.5, "transmission": 1, "roughness": 0.05, "dispersion": 0.3},
    "mirror": {"metallic": 1, "roughness": 0, "baseColor": [0.9, 0.9, 0.9]},
    "rough": {"metallic": 0, "roughness": 0.8, "baseColor": [0.7, 0.3, 0.2]},
    "half": {"metallic": 1, "roughness": 0.4, "baseColor": [1, 0.8, 0.4]}
  },
  "objects": [
    {"type": "sphere", "radius": 0.8, "material": "glass", "hero": true,
     "animation": {"keyframes": [{"time": 0, "position": [0, 0, 0]}, {"time": 5, "position": [0.5, 0.3, 0]},
                                 {"time": 10, "position": [0, 0, 0]}]}},
    {"type": "box", "center": [1.8, 0, 0], "halfExtents": [0.3, 0.3, 0.3], "material": "rough",
     "animation": {"orbit": {"axis": [0, 1, 0], "period": 3}, "spin": {"axis": [1, 1, 0], "period": 2}}},
    {"type": "mesh", "file": "cube.gltf", "center": [-1.8, 0, 0], "scale": 0.3, "material": "half",
     "animation": {"orbit": {"axis": [0, 1, 0.2], "period": -4}, "spin": {"axis": [0, 0, 1], "period": 1.5}}},
    {"type": "torus", "center": [0, 1.2, 0], "majorRadius": 0.5, "minorRadius": 0.12, "material": "mirror",
     "animation": {"spin": {"axis": [1, 0, 0], "period": 2.5}}},
    {"type": "plane", "center": [0, -1, 0], "size": [6, 6], "material": "rough"}
  ],
  "lights": [{"type": "directional", "direction": [-0.3, -1, -0.2], "intensity": 2},
             {"type": "point", "position": [0, 2, 2], "intensity": 3}],
  "probe": {"size": 32, "update": "everyFrame"}
})";

// What a run measured after its warm-up.
struct SoakResult {
  long rssSteadyKiB = 0, rssMaxKiB = 0;  // resident memory after the warm-up, and its maximum after
  long objectGrowth = 0;                 // live Vulkan objects at the worst sample minus after the warm-up
  long long memoryGrowth = 0;            // device memory bytes, likewise
  std::string growth;                    // what grew, for the message
  uint32_t validationErrors = 0;
  std::string firstValidationMessage;
  long leftBehind = 0;                   // objects the renderer and context left when destroyed
};

// A few MiB of slack on resident memory: glibc arenas and the validation layer's bookkeeping settle
// in steps; a leak of a kilobyte per frame is already more over 2000 frames.
constexpr long kRssToleranceKiB = 3 * 1024;

// A leak's memory for the self-test: pages mapped apart from malloc and written, so each is new
// resident memory. (Through malloc the heap the warm-up's pipeline compilations had freed took it
// in: at 64 KiB a frame no growth showed, at 1 MiB 189 of 225 MiB on 2026-12-18 and 3 of 225 MiB on
// 2026-12-22, after more pipelines were compiled in the warm-up.)
class MappedBlock {
 public:
  explicit MappedBlock(size_t bytes)
      : bytes_(bytes), data_(::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0)) {
    if (data_ == MAP_FAILED) throw std::runtime_error("soak: mmap failed");
    std::memset(data_, 1, bytes_);
  }
  ~MappedBlock() { ::munmap(data_, bytes_); }
  MappedBlock(const MappedBlock&) = delete;
  MappedBlock& operator=(const MappedBlock&) = delete;

 private:
  size_t bytes_;
  void* data_;
};

// `inject`: the soak's own self-test. Holds on to 1 MiB per frame (MappedBlock) and one extra
// buffer, as a leak would, so the checks below must see growth.
SoakResult soak(uint32_t frames, bool inject) {
  // The warm-up takes in one-time growth: on 2026-12-18 resident memory rose by about 4 MiB once,
  // near frame 200 (before or after it from run to run), and never again (4 000 frames ended at
  // the same 794.5 MiB either way); 500 frames of warm-up hold it.
  const uint32_t warmup = std::min(500u, frames / 4), sampleEvery = 50;
  SoakResult r;
  const Census beforeContext = census();
  {
    prism::ContextOptions options;
    options.validation = true;
    options.syncValidation = true;
    prism::Context ctx(options);
    prism::Scene scene = prism::parseScene(kSoakScene, "soak.json", PRISM_TEST_DATA);
    const Census beforeRenderer = census();
    std::vector<std::unique_ptr<MappedBlock>> held;
    std::vector<prism::Buffer> heldBuffers;
    {
      prism::RenderSettings settings;
      settings.width = 64;
      settings.height = 36;
      prism::Renderer renderer(ctx, scene, settings);
      const prism::TimingClock clock = prism::defaultClock(ctx);
      Census steady;
      for (uint32_t i = 0; i < frames; ++i) {
        renderer.renderFrame(i / 60.0, clock);
        if (i % 100 == 99) renderer.readDisplay();  // read-backs make and free staging buffers
        if (inject && i >= warmup) {
          held.push_back(std::make_unique<MappedBlock>(size_t(1024) * 1024));
          if (i == warmup + 10)
            heldBuffers.push_back(prism::createBuffer(ctx, 256, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, prism::MemoryUse::Upload));
        }
        if (i + 1 == warmup) {
          steady = census();
          r.rssSteadyKiB = r.rssMaxKiB = rssKiB();
        }
        if (i + 1 > warmup && (i + 1) % sampleEvery == 0) {
          Census now = census();
          if (now.total() - steady.total() > r.objectGrowth || (long long)(now.memoryBytes - steady.memoryBytes) > r.memoryGrowth) {
            r.objectGrowth = std::max(r.objectGrowth, now.total() - steady.total());
            r.memoryGrowth = std::max(r.memoryGrowth, (long long)now.memoryBytes - (long long)steady.memoryBytes);
            r.growth = "by frame " + std::to_string(i + 1) + ":" + now.diff(steady);
          }
          r.rssMaxKiB = std::max(r.rssMaxKiB, rssKiB());
        }
        if (ctx.validationErrors() && r.firstValidationMessage.empty()) {
          auto messages = ctx.validationMessages();
          r.firstValidationMessage = "at frame " + std::to_string(i) + ": " + (messages.empty() ? "" : messages.front());
        }
      }
      std::printf("soak%s: %u frames; after %u warm-up frames %ld KiB resident, at most %ld KiB later; %ld live Vulkan "
                  "objects, %llu bytes of device memory\n",
                  inject ? " (self-test, leaking on purpose)" : "", frames, warmup, r.rssSteadyKiB, r.rssMaxKiB,
                  steady.total(), (unsigned long long)steady.memoryBytes);
    }
    heldBuffers.clear();
    Census afterRenderer = census();
    r.leftBehind = afterRenderer.total() - beforeRenderer.total();
    if (r.leftBehind) r.growth += " renderer left:" + afterRenderer.diff(beforeRenderer);
    r.validationErrors = ctx.validationErrors();
  }
  Census end = census();
  r.leftBehind += end.total() - beforeContext.total();
  return r;
}

}  // namespace

TEST(Soak, ThousandsOfFramesGrowNothing) {
  const char* env = std::getenv("PRISM_SOAK_FRAMES");
  const uint32_t frames = env && *env ? uint32_t(std::strtoul(env, nullptr, 10)) : 2000u;
  // Fewer frames leave no steady state to compare with the warm-up (and 0 checks nothing at all).
  ASSERT_GE(frames, 400u) << "PRISM_SOAK_FRAMES='" << (env ? env : "") << "': at least 400 frames";
  SoakResult r = soak(frames, false);
  EXPECT_EQ(r.objectGrowth, 0) << "live Vulkan objects grew " << r.growth;
  EXPECT_EQ(r.memoryGrowth, 0) << "device memory grew " << r.growth;
  EXPECT_LE(r.rssMaxKiB - r.rssSteadyKiB, kRssToleranceKiB)
      << "resident memory grew from " << r.rssSteadyKiB << " KiB to " << r.rssMaxKiB << " KiB after the warm-up";
  EXPECT_EQ(r.leftBehind, 0) << r.growth;
  EXPECT_EQ(r.validationErrors, 0u) << r.firstValidationMessage;
}

// The checks above can fail: a run that holds on to memory and a buffer as a leak would is caught
// by each of them (and the counting sees the renderer's objects at all).
TEST(Soak, SelfTestSeesALeak) {
  SoakResult r = soak(300, true);
  EXPECT_EQ(r.objectGrowth, 2) << "a buffer and its memory: " << r.growth;
  EXPECT_GE(r.memoryGrowth, 256) << r.growth;
  EXPECT_GT(r.rssMaxKiB - r.rssSteadyKiB, kRssToleranceKiB);
  EXPECT_EQ(r.leftBehind, 0) << r.growth;
  EXPECT_EQ(r.validationErrors, 0u) << r.firstValidationMessage;
}
