// Random numbers and sample placement for the ground truth's area lights and
// ambient occlusion.
//
// Every random stream is seeded from (options seed, pixel index, purpose)
// through a hash, never from a shared generator, so that a pixel's samples
// do not depend on which thread traced it or in which order.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace sl::truth {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// What a stream is for; part of its seed so that streams never coincide.
enum class SamplePurpose : uint32_t { AreaLight = 1, AmbientOcclusion = 2 };

// A SplitMix64 stream for one pixel, light and purpose.
class PixelRng {
 public:
  PixelRng(uint32_t seed, uint64_t pixel, uint32_t light, SamplePurpose purpose)
      : state_(mix64(mix64(mix64(uint64_t(seed)) ^ pixel) ^ (uint64_t(light) << 32 | uint32_t(purpose)))) {}
  // Uniform in [0, 1): the top 24 bits, so every value is an exact float < 1.
  float next() {
    state_ = mix64(state_);
    return float(state_ >> 40) * 0x1.0p-24f;
  }

 private:
  uint64_t state_;
};

// Sample k of n in the unit square: the first gx * gy samples jitter one
// cell each of a gx x gy grid (gx = floor(sqrt n), gy = floor(n / gx)); the
// remaining n - gx * gy samples (none when n is a product like that) are
// uniform over the square.
inline glm::vec2 stratifiedSample(int k, int n, PixelRng& rng) {
  const int gx = std::max(1, int(std::sqrt(double(n))));
  const int gy = std::max(1, n / gx);
  const float u = rng.next(), v = rng.next();
  if (k >= gx * gy) return {u, v};
  const int column = k % gx, row = k / gx;  // the stratum: integer division on purpose
  return {(float(column) + u) / float(gx), (float(row) + v) / float(gy)};
}

// Shirley and Chiu's concentric map from the unit square to the unit disk.
inline glm::vec2 concentricDisk(glm::vec2 square) {
  const float a = 2.0f * square.x - 1.0f, b = 2.0f * square.y - 1.0f;
  if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
  float r, phi;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = glm::quarter_pi<float>() * (b / a);
  } else {
    r = b;
    phi = glm::half_pi<float>() - glm::quarter_pi<float>() * (a / b);
  }
  return {r * std::cos(phi), r * std::sin(phi)};
}

// An orthonormal basis (t, b, n) around unit n (Duff et al. 2017).
inline void basisAround(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

// A direction in the cone of half-angle `angle` around unit `axis`, uniform
// in solid angle.
inline glm::vec3 sampleCone(const glm::vec3& axis, float angle, glm::vec2 square) {
  const float cosTheta = 1.0f - square.x * (1.0f - std::cos(angle));
  const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
  const float phi = glm::two_pi<float>() * square.y;
  glm::vec3 t, b;
  basisAround(axis, t, b);
  return glm::normalize(sinTheta * std::cos(phi) * t + sinTheta * std::sin(phi) * b + cosTheta * axis);
}

// A cosine-weighted direction in the hemisphere around unit `normal`
// (Malley's method: the concentric disk lifted onto the hemisphere).
inline glm::vec3 sampleCosineHemisphere(const glm::vec3& normal, glm::vec2 square) {
  const glm::vec2 d = concentricDisk(square);
  const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  glm::vec3 t, b;
  basisAround(normal, t, b);
  return glm::normalize(d.x * t + d.y * b + z * normal);
}

}  // namespace sl::truth
