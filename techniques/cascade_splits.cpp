#include "techniques/cascade_splits.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/errors.h"

namespace sl {

SplitScheme parseSplitScheme(std::string_view text) {
  if (text == "uniform") return SplitScheme::Uniform;
  if (text == "logarithmic") return SplitScheme::Logarithmic;
  if (text == "practical") return SplitScheme::Practical;
  throw InputError("cascaded-shadow-map: split must be uniform, logarithmic or practical, not '" + std::string(text) +
                   "'");
}

std::vector<float> splitDistances(SplitScheme scheme, int cascades, float nearView, float maxView, float lambda) {
  if (!(cascades >= 1 && cascades <= kMaxCascades)) {
    throw InputError("cascaded-shadow-map: cascades must be a whole number in [1, 8]");
  }
  if (!(nearView > 0.0f && maxView > nearView && std::isfinite(maxView))) {
    throw InputError("cascaded-shadow-map: the split range needs 0 < near plane < max_distance (finite)");
  }
  if (!(lambda >= 0.0f && lambda <= 1.0f)) throw InputError("cascaded-shadow-map: lambda must be in [0, 1]");
  // In double, so that the closed forms hold to float precision.
  const double n = nearView, f = maxView;
  std::vector<float> splits(size_t(cascades) + 1);
  for (int i = 0; i <= cascades; ++i) {
    const double t = double(i) / double(cascades);
    const double uniform = n + (f - n) * t;
    const double logarithmic = n * std::pow(f / n, t);
    double c = uniform;
    if (scheme == SplitScheme::Logarithmic) c = logarithmic;
    if (scheme == SplitScheme::Practical) c = double(lambda) * logarithmic + (1.0 - double(lambda)) * uniform;
    splits[size_t(i)] = float(c);
  }
  // The ends are the range itself, not its rounding.
  splits.front() = nearView;
  splits.back() = maxView;
  return splits;
}

CascadeChoice chooseCascade(std::span<const float> splits, float viewDepth, float blendFraction) {
  CascadeChoice choice;
  const int cascades = int(splits.size()) - 1;
  if (cascades < 1 || !(viewDepth < splits.back())) return choice;  // beyond the maximum distance
  int c = 0;
  while (c + 1 < cascades && viewDepth >= splits[size_t(c) + 1]) ++c;
  choice.first = c;
  if (c + 1 < cascades && blendFraction > 0.0f) {
    const float end = splits[size_t(c) + 1];
    const float start = end - blendFraction * (end - splits[size_t(c)]);
    if (viewDepth > start) {
      choice.second = c + 1;
      choice.secondWeight = std::clamp((viewDepth - start) / (end - start), 0.0f, 1.0f);
    }
  }
  return choice;
}

DepthRange cascadeCoverage(std::span<const float> splits, int cascade, float blendFraction) {
  const size_t c = size_t(cascade);
  DepthRange range{splits[c], splits[c + 1]};
  if (cascade > 0) range.nearView = splits[c] - blendFraction * (splits[c] - splits[c - 1]);
  return range;
}

SliceSphere sliceBoundingSphere(float tanHalfFovY, float aspect, float nearView, float farView) {
  // A corner at depth z lies k z off the axis, k^2 = tan^2(x) + tan^2(y).
  // The centre equidistant from the near and the far corners is at
  // (n + f)(1 + k^2) / 2; past the far plane, the far corners' circle alone
  // is the smallest sphere (the near corners lie inside it).
  const double k2 = double(tanHalfFovY) * tanHalfFovY * (1.0 + double(aspect) * aspect);
  const double n = nearView, f = farView;
  const double centre = std::min(0.5 * (n + f) * (1.0 + k2), f);
  const double radius = std::sqrt((f - centre) * (f - centre) + f * f * k2);
  return {float(centre), float(radius)};
}

std::vector<glm::vec3> sliceCorners(const glm::mat4& worldFromView, float tanHalfFovY, float aspect, float nearView,
                                    float farView) {
  std::vector<glm::vec3> corners;
  for (const float depth : {nearView, farView}) {
    const float y = depth * tanHalfFovY, x = y * aspect;
    for (const glm::vec2 sign : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      corners.push_back(glm::vec3(worldFromView * glm::vec4(sign.x * x, sign.y * y, -depth, 1.0f)));
    }
  }
  return corners;
}

glm::mat4 lightFromWorldBasis(const glm::vec3& direction) {
  // Up: the world axis least aligned with the light, so the frame never
  // degenerates.
  const glm::vec3 a = glm::abs(direction);
  const glm::vec3 up = a.x <= a.y && a.x <= a.z ? glm::vec3(1, 0, 0) : (a.y <= a.z ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
  return glm::lookAtRH(glm::vec3(0.0f), direction, up);
}

namespace {

LightBox finishBox(const glm::mat4& lightFromWorld, LightBox box, int size) {
  box.texelWorldSize = 2.0f * std::max(box.halfX, box.halfY) / float(size);
  const glm::mat4 clipFromLight =
      glm::orthoRH_NO(box.centre.x - box.halfX, box.centre.x + box.halfX, box.centre.y - box.halfY,
                      box.centre.y + box.halfY, box.nearLight, box.farLight);
  box.clipFromWorld = clipFromLight * lightFromWorld;
  return box;
}

}  // namespace

LightBox fitStableBox(const glm::mat4& lightFromWorld, const glm::vec3& centreWorld, float radius, int size,
                      float nearLight, float farLight) {
  const float texel = 2.0f * radius / float(size - 1);
  const glm::vec3 centreLight = glm::vec3(lightFromWorld * glm::vec4(centreWorld, 1.0f));
  LightBox box;
  // Snap: the box's centre (and so its edges, a whole number of texels
  // away) on the world-fixed grid of texel corners.
  box.centre = glm::vec2(std::round(centreLight.x / texel), std::round(centreLight.y / texel)) * texel;
  box.halfX = box.halfY = 0.5f * texel * float(size);
  box.nearLight = nearLight;
  box.farLight = farLight;
  return finishBox(lightFromWorld, box, size);
}

LightRect lightRect(const glm::mat4& lightFromWorld, std::span<const glm::vec3> pointsWorld) {
  LightRect rect{glm::vec2(INFINITY), glm::vec2(-INFINITY)};
  for (const glm::vec3& pWorld : pointsWorld) {
    const glm::vec2 pLight = glm::vec2(lightFromWorld * glm::vec4(pWorld, 1.0f));
    rect.lo = glm::min(rect.lo, pLight);
    rect.hi = glm::max(rect.hi, pLight);
  }
  return rect;
}

LightRect intersectRects(const LightRect& a, const LightRect& b) {
  const LightRect common{glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)};
  return common.lo.x < common.hi.x && common.lo.y < common.hi.y ? common : b;
}

LightBox fitRectBox(const glm::mat4& lightFromWorld, const LightRect& rect, int size, float nearLight, float farLight) {
  LightBox box;
  box.centre = 0.5f * (rect.lo + rect.hi);
  box.halfX = std::max(0.5f * rect.extent().x, 1e-6f);
  box.halfY = std::max(0.5f * rect.extent().y, 1e-6f);
  box.nearLight = nearLight;
  box.farLight = farLight;
  return finishBox(lightFromWorld, box, size);
}

}  // namespace sl
