// The reference renderer (shaders/reference.comp): the scene ray traced per pixel in compute, with
// exact recursive reflection and refraction, no probe. The ground truth the probe's shortcuts are
// measured against (image error in tests and in the benchmark).
#pragma once
#include <vector>

#include "io/image_io.h"
#include "passes/hdr_target.h"
#include "passes/trace_features.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class ReferencePass {
 public:
  // `samples`: rays per lobe where a path ends on a rough or diffuse surface (reference.comp).
  // `shapes`: the scene's (shapeMask).
  // `shapes`, `textured`: the trace shaders' specialization constants 1 and 2 (shared.h).
  ReferencePass(const Context& ctx, uint32_t width, uint32_t height, uint32_t samples, const TraceFeatures& features);
  // Leaves the image in kHdrReadyState (what the tone mapper and the read-back expect).
  void record(VkCommandBuffer cmd, std::span<const Bind> scene);
  const Image& hdr() const { return hdr_; }
  // The pixels where the reference's primary ray hit object `object` (its read-back hdr() carries
  // 1 + that index in alpha): a mask for compareImages.
  static std::vector<uint8_t> objectMask(const ImageData& referenceHdr, uint32_t object);

 private:
  const Context& ctx_;
  Image hdr_;
  Program program_;
  uint32_t samples_;
};

}  // namespace prism
