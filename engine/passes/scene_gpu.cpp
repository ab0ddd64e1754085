#include "passes/scene_gpu.h"

#include <cmath>
#include <cstring>

#include "io/image_io.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

glm::vec3 latLongMean(const ImageData& img) {
  glm::dvec3 sum(0.0);
  double weight = 0.0;
  for (uint32_t y = 0; y < img.height; ++y) {
    double lat = M_PI * (0.5 - (y + 0.5) / img.height);
    double w = std::cos(lat);
    for (uint32_t x = 0; x < img.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        float v = img.at(x, y, c);
        if (std::isfinite(v)) sum[c] += w * v;
      }
      weight += w;
    }
  }
  return glm::vec3(sum / weight);
}

EnvironmentMap loadEnvironment(const Context& ctx, CommandRunner& runner, const Environment& env) {
  ImageData img;
  if (env.file.empty()) {
    img.width = img.height = 1;
    img.pixels = {env.color.r, env.color.g, env.color.b, 1.0f};
  } else {
    img = readImage(env.file);
    if (img.width != 2 * img.height)
      throw Error(env.file.string() + ": a lat-long environment must be twice as wide as high, it is " +
                  std::to_string(img.width) + "x" + std::to_string(img.height));
    for (float& v : img.pixels)
      if (!std::isfinite(v) || v < 0.0f) v = 0.0f;  // non-finite or negative radiance becomes black
  }
  EnvironmentMap e;
  e.mean = latLongMean(img);
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), VK_FORMAT_R32G32B32A32_SFLOAT, &fp);
  if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
    throw Error("the device cannot filter RGBA32F images linearly");
  ImageDesc desc;
  desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  desc.width = img.width;
  desc.height = img.height;
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  e.image = createImage(ctx, desc);
  uploadImage(ctx, runner, e.image, std::as_bytes(std::span(img.pixels)),
              {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  // Longitude wraps, latitude clamps.
  e.sampler = createSampler(ctx, {VK_FILTER_LINEAR, VK_SAMPLER_MIPMAP_MODE_NEAREST, VK_SAMPLER_ADDRESS_MODE_REPEAT,
                                  VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE});
  return e;
}

namespace {
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
template <class T>
VkDeviceSize arrayBytes(size_t n) {
  return VkDeviceSize(sizeof(T) * std::max<size_t>(n, 1));  // never a zero-sized buffer
}
}  // namespace

SceneGpu::SceneGpu(const Context& ctx, CommandRunner& runner, const Scene& scene)
    : frame_(createBuffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload)),
      spheres_(createBuffer(ctx, arrayBytes<gpu::GpuSphere>(scene.objects.size()), kStorage, MemoryUse::Upload)),
      materials_(createBuffer(ctx, arrayBytes<gpu::GpuMaterial>(scene.materials.size()), kStorage, MemoryUse::Upload)),
      lights_(createBuffer(ctx, arrayBytes<gpu::GpuLight>(scene.lights.size()), kStorage, MemoryUse::Upload)),
      env_(loadEnvironment(ctx, runner, scene.environment)) {
  auto* mats = static_cast<gpu::GpuMaterial*>(materials_.mapped);
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    mats[i] = {glm::vec4(m.baseColor, 1.0f), glm::vec4(m.metallic, m.roughness, m.ior, m.transmission),
               glm::vec4(m.emissive, 0.0f)};
  }
  auto* lights = static_cast<gpu::GpuLight*>(lights_.mapped);
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    bool dir = l.type == Light::Type::Directional;
    lights[i] = {glm::vec4(dir ? l.direction : l.position, dir ? float(PRISM_LIGHT_DIRECTIONAL) : float(PRISM_LIGHT_POINT)),
                 glm::vec4(l.color * l.intensity, 0.0f)};
  }
  binds_ = {Bind::buf(PRISM_BIND_FRAME, frame_.buffer), Bind::buf(PRISM_BIND_SPHERES, spheres_.buffer),
            Bind::buf(PRISM_BIND_MATERIALS, materials_.buffer), Bind::buf(PRISM_BIND_LIGHTS, lights_.buffer),
            Bind::sampled(PRISM_BIND_ENV, env_.image.view, env_.sampler)};
}

void SceneGpu::update(const Scene& scene, double time, const glm::mat4& viewProj, const glm::vec3& eye,
                      uint32_t probeSize, uint32_t probeLevels) {
  auto* spheres = static_cast<gpu::GpuSphere*>(spheres_.mapped);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    spheres[i] = {glm::vec4(objectCenter(o, time), o.radius), glm::uvec4(o.material, o.hero ? 1u : 0u, 0u, 0u)};
  }
  gpu::FrameUniforms& u = uniforms_;
  u.viewProj = viewProj;
  u.invViewProj = glm::inverse(viewProj);
  u.eye = glm::vec4(eye, 1.0f);
  u.probe = glm::vec4(probePosition(scene, time), float(probeSize));
  u.counts = glm::uvec4(uint32_t(scene.objects.size()), uint32_t(scene.lights.size()), probeLevels, 0u);
  u.env = glm::vec4(scene.environment.intensity, float(time), 0.0f, 0.0f);
  u.ambient = glm::vec4(env_.mean * scene.environment.intensity, 0.0f);
  std::memcpy(frame_.mapped, &u, sizeof(u));
}

}  // namespace prism
