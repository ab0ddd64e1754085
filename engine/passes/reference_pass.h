// The reference renderer (shaders/reference.comp): the scene ray traced per pixel in compute, with
// exact recursive reflection and refraction, no probe. The ground truth the probe's shortcuts are
// measured against (image error in tests and in the benchmark).
#pragma once
#include <vector>

#include "io/image_io.h"
#include "passes/environment.h"
#include "passes/hdr_target.h"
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
  ReferencePass(const Context& ctx, CommandRunner& runner, const EnvironmentMap& env, uint32_t width, uint32_t height,
                uint32_t samples, const TraceFeatures& features);
  // Leaves the image in kHdrReadyState (what the tone mapper and the read-back expect). `seed`: the
  // run; runs with different seeds are independent estimates (their difference measures the noise).
  void record(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t seed);
  // Face size of the environment's sampling table (0: the environment holds no light).
  uint32_t environmentTableSize() const { return envTableSize_; }
  const Image& hdr() const { return hdr_; }
  // The pixels where the reference's primary ray hit object `object` (its read-back hdr() carries
  // 1 + that index in alpha): a mask for compareImages.
  static std::vector<uint8_t> objectMask(const ImageData& referenceHdr, uint32_t object);

 private:
  const Context& ctx_;
  Image hdr_;
  Program program_;
  uint32_t samples_;
  Buffer envTable_;
  uint32_t envTableSize_ = 0;
};

}  // namespace prism
