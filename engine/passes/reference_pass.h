// The reference renderer (shaders/reference.comp): the scene ray traced per pixel in compute, with
// exact recursive reflection and refraction, no probe. The ground truth the probe's shortcuts are
// measured against (image error in tests and in the benchmark).
#pragma once
#include <vector>

#include "io/image_io.h"
#include "passes/environment.h"
#include "passes/hdr_target.h"
#include "passes/loop_budget.h"
#include "passes/trace_features.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class ReferencePass {
 public:
  // `samples`: rays per strategy where a path ends on a rough or diffuse surface (reference.comp).
  // `features`: the trace shaders' specialization constants (shared.h). `env`: the scene's distant
  // environment, read back once for its sampling table (environment_sampler.h).
  // `slices`: the dispatches the gather rays take to start with (1..samples; more on their own
  // where a frame runs out of the loop budget: budgetSpent, moreSlices).
  ReferencePass(const Context& ctx, CommandRunner& runner, const EnvironmentMap& env, uint32_t width, uint32_t height,
                uint32_t samples, const TraceFeatures& features, uint32_t slices = 1);
  // Leaves the image in kHdrReadyState (what the tone mapper and the read-back expect). `seed`: the
  // run; runs with different seeds are independent estimates (their difference measures the noise).
  // The gather rays go in slices(), one dispatch each, every dispatch a share of each strategy's
  // rays (the same rays and the same image, to float rounding, however many).
  void record(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t seed);
  bool shadowGrids() const { return grids_; }  // its shadow rays test their grid cell's objects (TraceFeatures::shadowGrids)
  // After a recorded frame ran: whether some invocation ran out of the device's loop budget
  // (shaders/loop_budget.glsl; lavapipe's 65 535 iterations an invocation), which leaves its pixels
  // wrong. Then moreSlices() and render the frame again.
  bool budgetSpent(CommandRunner& runner) const;
  // About twice the slices (at most one ray of each strategy a slice; prism::Error past that,
  // naming the device's limit). Kept for the pass's later frames.
  void moreSlices();
  uint32_t slices() const { return slices_; }
  // Face size of the environment's sampling table (0: the environment holds no light).
  uint32_t environmentTableSize() const { return envTableSize_; }
  const Image& hdr() const { return hdr_; }
  // The pixels where the reference's primary ray hit object `object` (its read-back hdr() carries
  // 1 + that index in alpha): a mask for compareImages.
  static std::vector<uint8_t> objectMask(const ImageData& referenceHdr, uint32_t object);

 private:
  // slices_ from a wish (1..samples: the dispatches record() makes of it) and the sums' buffer
  // for them.
  void useSlices(uint32_t slices);

  const Context& ctx_;
  Image hdr_;
  Program program_;
  bool grids_;
  uint32_t samples_;
  uint32_t slices_ = 1;
  Buffer sums_;  // GpuGatherSums per pixel and gather (with one slice, a stand-in of one)
  LoopBudgetCount budget_;  // the frame's (reset by each record)
  Buffer envTable_;
  uint32_t envTableSize_ = 0;
};

}  // namespace prism
