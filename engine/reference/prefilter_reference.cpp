#include "reference/prefilter_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "base/error.h"

namespace prism::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;

// shaders/cube_map.h's cubeDirection in double (the GLSL-shared one is float only): (sc, tc) in
// [-1, 1] on face `face`, the Vulkan table of docs/CONVENTIONS.md.
glm::dvec3 cubeDirectionD(uint32_t face, double sc, double tc) {
  switch (face) {
    case 0: return {1.0, -tc, -sc};
    case 1: return {-1.0, -tc, sc};
    case 2: return {sc, 1.0, tc};
    case 3: return {sc, -1.0, -tc};
    case 4: return {sc, -tc, 1.0};
    default: return {-sc, -tc, -1.0};
  }
}

// Face-plane coordinate in [-1, 1] of texel edge k of n.
double edge(uint32_t k, uint32_t n) { return 2.0 * double(k) / double(n) - 1.0; }

// The solid angle of the plane rectangle [x0,x1] × [y0,y1] at distance 1 (the (sc, tc) map of every
// face is an isometry of that plane, so one formula serves all six).
double rectSolidAngle(double x0, double y0, double x1, double y1) {
  auto f = [](double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); };
  return f(x0, y0) - f(x0, y1) - f(x1, y0) + f(x1, y1);
}

double texelSolidAngle(uint32_t i, uint32_t j, uint32_t n) {
  return rectSolidAngle(edge(i, n), edge(j, n), edge(i + 1, n), edge(j + 1, n));
}

glm::dvec3 texelCentre(uint32_t face, uint32_t i, uint32_t j, uint32_t n) {
  return glm::normalize(cubeDirectionD(face, (2.0 * i + 1.0) / n - 1.0, (2.0 * j + 1.0) / n - 1.0));
}

bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// rgb of pixel `p` (grey replicated); the caller zeroes and counts non-finite ones.
glm::dvec3 pixelRgb(const ImageData& img, size_t p) {
  const float* px = img.pixels.data() + p * img.channels;
  if (img.channels < 3) return glm::dvec3(px[0]);
  return {px[0], px[1], px[2]};
}

void checkImage(const ImageData& img, uint32_t w, uint32_t h, const char* what) {
  if (img.width != w || img.height != h || img.channels == 0 ||
      img.pixels.size() != size_t(w) * h * img.channels)
    throw Error(std::string(what) + ": image is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                " with " + std::to_string(img.pixels.size()) + " floats, expected " + std::to_string(w) + "x" +
                std::to_string(h));
}

void addTexel(Environment& env, glm::dvec3 dir, double omega, glm::dvec3 rgb) {
  if (!finite3(rgb)) {
    rgb = glm::dvec3(0.0);
    ++env.nonFinite;
  }
  env.texels.push_back({dir, omega, rgb});
}

glm::dvec3 unitOrThrow(glm::dvec3 v, const char* what) {
  double len = glm::length(v);
  if (!(len > 0.0) || !std::isfinite(len)) throw Error(std::string(what) + ": direction must be finite and non-zero");
  return v / len;
}

void checkRoughness(double roughness) {
  if (!(roughness >= 0.0) || !std::isfinite(roughness))
    throw Error("prefilterGGX: roughness must be finite and >= 0, got " + std::to_string(roughness));
}

glm::dvec3 nearestUnit(const Environment& env, glm::dvec3 n) {
  double best = -2.0;
  glm::dvec3 radiance(0.0);
  for (const EnvTexel& t : env.texels) {
    double c = glm::dot(t.dir, n);
    if (c > best) {
      best = c;
      radiance = t.radiance;
    }
  }
  return radiance;
}

// prefilterGGX for a unit n and validated roughness.
glm::dvec3 prefilterUnit(const Environment& env, glm::dvec3 n, double roughness) {
  const double alpha = roughness * roughness;
  const double a2 = alpha * alpha;
  if (a2 == 0.0) return nearestUnit(env, n);
  glm::dvec3 sum(0.0);
  double weight = 0.0;
  for (const EnvTexel& t : env.texels) {
    double nl = glm::dot(n, t.dir);
    if (nl <= 0.0) continue;
    // With h = (l + n)/|l + n|: (n·h)² = (1 + n·l)/2 and 1 − (n·h)² = |n × l|²/(2(1 + n·l)), so the
    // GGX denominator (n·h)²(α² − 1) + 1 needs no cancelling 1 − cos². D ∝ (α²/d)², which is ≤ 4
    // here: no overflow however small α is; the far tail may underflow to 0, which is harmless.
    glm::dvec3 c = glm::cross(n, t.dir);
    double onePlus = 1.0 + nl;
    double d = glm::dot(c, c) / (2.0 * onePlus) + a2 * onePlus * 0.5;
    double q = a2 / d;
    double w = q * q * nl * t.solidAngle;
    sum += w * t.radiance;
    weight += w;
  }
  if (!(weight > 0.0) || !std::isfinite(weight) || !finite3(sum)) return nearestUnit(env, n);
  return sum / weight;
}

// Real SH basis (see the header for the constants and the axis convention); d is a unit vector.
std::array<double, 9> shBasis(glm::dvec3 d) {
  const double c0 = 0.5 * std::sqrt(1.0 / kPi);
  const double c1 = std::sqrt(3.0 / (4.0 * kPi));
  const double c2 = std::sqrt(15.0 / (4.0 * kPi));
  const double c20 = std::sqrt(5.0 / (16.0 * kPi));
  const double c22 = std::sqrt(15.0 / (16.0 * kPi));
  const double x = d.x, y = d.y, z = d.z;
  return {c0,
          c1 * y, c1 * z, c1 * x,
          c2 * x * y, c2 * y * z, c20 * (3.0 * z * z - 1.0), c2 * x * z, c22 * (x * x - y * y)};
}

}  // namespace

double ggxLobeWeightIntegral(double roughness) {
  const double alpha = roughness * roughness, a2 = alpha * alpha;
  if (!(a2 > 0.0)) throw Error("ggxLobeWeightIntegral: roughness must be positive");
  // du = (u + a2) ds: the integrand becomes (1 - u) / ((1 + u)(u + a2)).
  const double s0 = std::log(a2), s1 = std::log(1.0 + a2);
  const int steps = 4096;
  const double h = (s1 - s0) / steps;
  auto f = [&](double s) {
    double u = std::max(0.0, std::exp(s) - a2);
    return (1.0 - u) / ((1.0 + u) * (u + a2));
  };
  double sum = f(s0) + f(s1);
  for (int k = 1; k < steps; ++k) sum += f(s0 + k * h) * (k % 2 ? 4.0 : 2.0);
  return 4.0 * kPi * a2 * a2 * sum * h / 3.0;
}


Environment fromCube(const CubeImage& cube) {
  const uint32_t n = cube.size;
  if (n == 0) throw Error("fromCube: cube has size 0");
  for (uint32_t f = 0; f < 6; ++f) checkImage(cube.faces[f], n, n, ("fromCube: face " + std::to_string(f)).c_str());
  Environment env;
  env.texels.reserve(size_t(6) * n * n);
  forEachCubeTexel(n, [&](uint32_t f, uint32_t i, uint32_t j) {
    addTexel(env, texelCentre(f, i, j, n), texelSolidAngle(i, j, n), pixelRgb(cube.faces[f], size_t(j) * n + i));
  });
  return env;
}

Environment fromLatLong(const ImageData& latlong) {
  const uint32_t w = latlong.width, h = latlong.height;
  if (w == 0 || h == 0) throw Error("fromLatLong: empty image");
  checkImage(latlong, w, h, "fromLatLong");
  Environment env;
  env.texels.reserve(size_t(w) * h);
  const double dPhi = 2.0 * kPi / w;
  for (uint32_t j = 0; j < h; ++j) {
    // Latitudes of the row's top and bottom edges and its centre (v = 0 is +Y).
    double latTop = kPi * (0.5 - double(j) / h);
    double latBottom = kPi * (0.5 - double(j + 1) / h);
    double lat = kPi * (0.5 - (j + 0.5) / h);
    double omega = dPhi * (std::sin(latTop) - std::sin(latBottom));
    for (uint32_t i = 0; i < w; ++i) {
      double lon = kPi * (1.0 - 2.0 * (i + 0.5) / w);  // u = 0 is +π, longitude 0 is +Z, +π/2 is +X
      glm::dvec3 dir(std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat));
      addTexel(env, dir, omega, pixelRgb(latlong, size_t(j) * w + i));
    }
  }
  return env;
}

glm::dvec3 nearestRadiance(const Environment& env, glm::dvec3 dir) {
  return nearestUnit(env, unitOrThrow(dir, "nearestRadiance"));
}

glm::dvec3 prefilterGGX(const Environment& env, glm::dvec3 R, double roughness) {
  checkRoughness(roughness);
  return prefilterUnit(env, unitOrThrow(R, "prefilterGGX"), roughness);
}

glm::dvec3 irradiance(const Environment& env, glm::dvec3 n) {
  n = unitOrThrow(n, "irradiance");
  glm::dvec3 sum(0.0);
  double weight = 0.0;
  for (const EnvTexel& t : env.texels) {
    double nl = glm::dot(n, t.dir);
    if (nl <= 0.0) continue;
    sum += (nl * t.solidAngle) * t.radiance;
    weight += nl * t.solidAngle;
  }
  return weight > 0.0 ? sum * (kPi / weight) : glm::dvec3(0.0);
}

SH9 projectRadianceSH9(const Environment& env) {
  SH9 sh{};
  sh.fill(glm::dvec3(0.0));
  for (const EnvTexel& t : env.texels) {
    std::array<double, 9> y = shBasis(t.dir);
    for (int k = 0; k < 9; ++k) sh[k] += (y[k] * t.solidAngle) * t.radiance;
  }
  return sh;
}

SH9 irradianceSH9(const SH9& radiance) {
  const double a[3] = {kPi, 2.0 * kPi / 3.0, kPi / 4.0};
  SH9 e = radiance;
  for (int k = 0; k < 9; ++k) e[k] *= a[k == 0 ? 0 : k < 4 ? 1 : 2];
  return e;
}

glm::dvec3 evalSH9(const SH9& coeffs, glm::dvec3 n) {
  std::array<double, 9> y = shBasis(unitOrThrow(n, "evalSH9"));
  glm::dvec3 v(0.0);
  for (int k = 0; k < 9; ++k) v += y[k] * coeffs[k];
  return v;
}

double levelRoughness(uint32_t level, uint32_t levelCount) {
  if (levelCount <= 1) return 0.0;
  return std::min(1.0, double(level) / double(levelCount - 1));
}

double roughnessLod(double roughness, uint32_t levelCount) {
  if (levelCount <= 1) return 0.0;
  return roughness * double(levelCount - 1);
}

CubeImage prefilterCube(const Environment& env, uint32_t size, double roughness, unsigned threads) {
  checkRoughness(roughness);
  if (size == 0) throw Error("prefilterCube: size must be > 0");
  CubeImage cube = makeCube(size);
  for (ImageData& face : cube.faces) std::fill(face.pixels.begin(), face.pixels.end(), 1.0f);  // alpha 1
  // Rows (face, j) interleaved over the threads; each texel is computed by the same serial code, so
  // the result is bit-identical for any thread count.
  const uint32_t rows = 6 * size;
  auto work = [&](unsigned first, unsigned stride) {
    for (uint32_t r = first; r < rows; r += stride) {
      uint32_t f = r / size, j = r % size;
      for (uint32_t i = 0; i < size; ++i) {
        glm::dvec3 v = prefilterUnit(env, texelCentre(f, i, j, size), roughness);
        float* px = cube.faces[f].pixels.data() + (size_t(j) * size + i) * 4;
        px[0] = float(v.x);
        px[1] = float(v.y);
        px[2] = float(v.z);
      }
    }
  };
  threads = std::clamp(threads, 1u, rows);
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t, threads);
  work(0, threads);
  for (std::thread& t : pool) t.join();
  return cube;
}

double relativeRMSE(const CubeImage& test, const CubeImage& ref) {
  const uint32_t n = ref.size;
  if (n == 0 || test.size != n) throw Error("relativeRMSE: cube sizes differ or are 0");
  for (uint32_t f = 0; f < 6; ++f) {
    checkImage(test.faces[f], n, n, "relativeRMSE: test");
    checkImage(ref.faces[f], n, n, "relativeRMSE: ref");
  }
  double err = 0.0, norm = 0.0;
  bool bad = false;
  forEachCubeTexel(n, [&](uint32_t f, uint32_t i, uint32_t j) {
        double omega = texelSolidAngle(i, j, n);
        size_t p = size_t(j) * n + i;
        glm::dvec3 a = pixelRgb(test.faces[f], p), b = pixelRgb(ref.faces[f], p);
        if (!finite3(a)) bad = true;
        if (!finite3(b)) throw Error("relativeRMSE: the reference holds a non-finite texel");
        glm::dvec3 d = a - b;
        err += omega * glm::dot(d, d);
        norm += omega * glm::dot(b, b);
      });
  if (bad) return std::numeric_limits<double>::infinity();
  if (!(norm > 0.0)) throw Error("relativeRMSE: the reference is zero everywhere");
  return std::sqrt(err / norm);
}

glm::dvec3 meanRadiance(const Environment& env) {
  glm::dvec3 sum(0.0);
  double omega = 0.0;
  for (const EnvTexel& t : env.texels) {
    sum += t.solidAngle * t.radiance;
    omega += t.solidAngle;
  }
  return omega > 0.0 ? sum / omega : glm::dvec3(0.0);
}

glm::dvec3 meanRadiance(const CubeImage& cube) { return meanRadiance(fromCube(cube)); }

}  // namespace prism::reference
