#include "pipeline/report/classify.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "pipeline/passes.h"

namespace sl::report {

const char* pixelClassName(PixelClass c) {
  switch (c) {
    case PixelClass::Background: return "background";
    case PixelClass::Excluded: return "excluded";
    case PixelClass::FacingAway: return "facing_away";
    case PixelClass::CorrectLit: return "correct_lit";
    case PixelClass::CorrectShadowed: return "correct_shadowed";
    case PixelClass::FalseShadowAcne: return "false_shadow_acne";
    case PixelClass::FalseShadowOther: return "false_shadow_other";
    case PixelClass::FalseLightContact: return "false_light_contact";
    case PixelClass::FalseLightOther: return "false_light_other";
    case PixelClass::Count: break;
  }
  return "?";
}

// ---- Expected stencil counts -----------------------------------------------------

int expectedClosedVolumes(const truth::TruthFrame& truth, size_t pixel) {
  return truth.crossingsLightFacing.empty() ? 0 : int(truth.crossingsLightFacing[pixel]);
}

int expectedTriangleVolumes(const truth::TruthFrame& truth, size_t pixel) {
  if (truth.crossingsLightFacing.empty()) return 0;
  return int(truth.crossingsLightFacing[pixel]) + int(truth.crossingsAwayFacing[pixel]);
}

int expectedSignedVolumes(const truth::TruthFrame& truth, size_t pixel) {
  if (truth.crossingsLightFacing.empty()) return 0;
  return int(truth.crossingsLightFacing[pixel]) - int(truth.crossingsAwayFacing[pixel]);
}

ExpectedStencil expectedStencilByName(const std::string& name) {
  if (name == "closed") return expectedClosedVolumes;
  if (name == "triangles") return expectedTriangleVolumes;
  if (name == "signed") return expectedSignedVolumes;
  return {};
}

float contactDistanceFor(const Scene& scene, float fraction) {
  return fraction * glm::length(scene.boundsMax - scene.boundsMin);
}

// ---- Boundary ------------------------------------------------------------------

namespace {

bool covered(const Frame& frame, size_t p) { return frame.position[p].w > 0.0f; }

// 1 where a set pixel of `mask` lies within `radius` (Chebyshev), through a
// summed-area table: O(pixels) whatever the radius.
std::vector<uint8_t> dilate(const std::vector<uint8_t>& mask, int width, int height, int radius) {
  const size_t stride = size_t(width) + 1;
  std::vector<int64_t> sum(stride * (size_t(height) + 1), 0);
  for (int y = 0; y < height; ++y) {
    int64_t row = 0;
    for (int x = 0; x < width; ++x) {
      row += mask[size_t(y) * size_t(width) + size_t(x)];
      sum[(size_t(y) + 1) * stride + size_t(x) + 1] = sum[size_t(y) * stride + size_t(x) + 1] + row;
    }
  }
  std::vector<uint8_t> out(mask.size(), 0);
  for (int y = 0; y < height; ++y) {
    const size_t y0 = size_t(std::max(0, y - radius)), y1 = size_t(std::min(height, y + radius + 1));
    for (int x = 0; x < width; ++x) {
      const size_t x0 = size_t(std::max(0, x - radius)), x1 = size_t(std::min(width, x + radius + 1));
      const int64_t n = sum[y1 * stride + x1] - sum[y0 * stride + x1] - sum[y1 * stride + x0] + sum[y0 * stride + x0];
      out[size_t(y) * size_t(width) + size_t(x)] = n > 0 ? 1 : 0;
    }
  }
  return out;
}

void checkShapes(const Frame& frame, const truth::TruthFrame& truth, std::span<const Light> lights, int light) {
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  if (truth.width != frame.width || truth.height != frame.height)
    throw std::invalid_argument("classify: the truth is not the size of the frame");
  if (truth.lightCount != frame.lightCount || size_t(frame.lightCount) != lights.size())
    throw std::invalid_argument("classify: the frame, the truth and the light list differ in light count");
  if (light < 0 || light >= frame.lightCount) throw std::invalid_argument("classify: no light " + std::to_string(light));
  if (frame.position.size() != pixels || frame.normal.size() != pixels ||
      frame.visibility.size() != pixels * size_t(frame.lightCount) ||
      truth.visibility.size() != pixels * size_t(truth.lightCount))
    throw std::invalid_argument("classify: frame or truth planes have the wrong size");
}

}  // namespace

std::vector<uint8_t> trueShadowBoundary(const Frame& frame, const truth::TruthFrame& truth, int light) {
  const int width = frame.width, height = frame.height;
  const size_t lightCount = size_t(truth.lightCount);
  auto lit = [&](size_t p) { return truth.visibility[p * lightCount + size_t(light)] >= kLitThreshold; };
  std::vector<uint8_t> boundary(size_t(width) * size_t(height), 0);
  // Each horizontal and vertical neighbour pair marks both of its pixels.
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = size_t(y) * size_t(width) + size_t(x);
      if (!covered(frame, p)) continue;
      if (x + 1 < width && covered(frame, p + 1) && lit(p) != lit(p + 1)) boundary[p] = boundary[p + 1] = 1;
      const size_t below = p + size_t(width);
      if (y + 1 < height && covered(frame, below) && lit(p) != lit(below)) boundary[p] = boundary[below] = 1;
    }
  }
  return boundary;
}

// ---- Count edges -------------------------------------------------------------------

std::vector<uint8_t> countEdges(const Frame& frame, const truth::TruthFrame& truth, const ExpectedStencil& expected,
                                int radius) {
  const int width = frame.width, height = frame.height;
  const size_t pixels = size_t(width) * size_t(height);
  std::vector<int> count(pixels, 0);
  for (size_t p = 0; p < pixels; ++p)
    if (covered(frame, p)) count[p] = expected(truth, p);
  std::vector<uint8_t> edge(pixels, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = size_t(y) * size_t(width) + size_t(x);
      if (!covered(frame, p)) continue;
      for (int dy = -radius; dy <= radius && !edge[p]; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const size_t q = size_t(ny) * size_t(width) + size_t(nx);
          const bool otherTriangle = frame.meshId[q] != frame.meshId[p] || frame.primitiveId[q] != frame.primitiveId[p];
          if (!covered(frame, q) || count[q] != count[p] || (std::abs(dx) <= 1 && std::abs(dy) <= 1 && otherTriangle)) {
            edge[p] = 1;
            break;
          }
        }
      }
    }
  }
  return edge;
}

// ---- Classification --------------------------------------------------------------

Classification classify(const Frame& frame, const truth::TruthFrame& truth, std::span<const Light> lights,
                        const ClassifyOptions& options) {
  checkShapes(frame, truth, lights, options.light);
  if (options.aliasingRadius < 0) throw std::invalid_argument("classify: aliasing radius < 0");
  if (options.expectedStencil &&
      (frame.stencil.size() != size_t(frame.width) * size_t(frame.height) || truth.crossingsLightFacing.empty()))
    throw std::invalid_argument("classify: a stencil check needs the frame's stencil and the truth's crossings");
  if (options.expectedStencil && truth.crossingsLight != options.light)
    throw std::invalid_argument("classify: the truth counted crossings for another light than the judged one");
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  const size_t lightCount = size_t(frame.lightCount), l = size_t(options.light);
  const Light& light = lights[l];

  Classification result;
  result.width = frame.width;
  result.height = frame.height;
  result.pixelClass.assign(pixels, PixelClass::Background);
  result.nearBoundary =
      dilate(trueShadowBoundary(frame, truth, options.light), frame.width, frame.height, options.aliasingRadius);
  result.stencilChecked = bool(options.expectedStencil);
  const std::vector<uint8_t> edges =
      options.expectedStencil ? countEdges(frame, truth, options.expectedStencil, options.aliasingRadius)
                              : std::vector<uint8_t>();
  ClassCounts& counts = result.counts;
  double absSum = 0.0, squareSum = 0.0;

  for (size_t p = 0; p < pixels; ++p) {
    // Step 1: background and primary-visibility disagreements are not judged.
    if (!covered(frame, p)) {
      ++counts.background;
      continue;
    }
    if (!truth.primaryMismatch.empty() && truth.primaryMismatch[p]) {
      result.pixelClass[p] = PixelClass::Excluded;
      ++counts.excluded;
      continue;
    }
    const glm::vec3 pWorld(frame.position[p]), normal(frame.normal[p]);
    const bool facesLight = glm::dot(normal, directionToLight(light, pWorld)) > 0.0f;
    if (!facesLight) {
      result.pixelClass[p] = PixelClass::FacingAway;
      ++counts.facingAway;
      continue;
    }
    ++counts.counted;
    const float techniqueVisibility = frame.visibility[p * lightCount + l];
    const float truthVisibility = truth.visibility[p * lightCount + l];
    const double error = double(techniqueVisibility) - double(truthVisibility);
    absSum += std::abs(error);
    squareSum += error * error;

    // Step 2: the class, from the two lit states.
    const bool techniqueLit = techniqueVisibility >= kLitThreshold, truthLit = truthVisibility >= kLitThreshold;
    PixelClass c;
    if (techniqueLit == truthLit) {
      c = truthLit ? PixelClass::CorrectLit : PixelClass::CorrectShadowed;
    } else if (truthLit) {
      const bool casterKnown = !frame.shadowCaster.empty();
      const bool selfShadowed = !casterKnown || frame.shadowCaster[p * lightCount + l] == frame.meshId[p];
      c = selfShadowed ? PixelClass::FalseShadowAcne : PixelClass::FalseShadowOther;
    } else {
      const float blocker = truth.blockerDistance.empty() ? INFINITY : truth.blockerDistance[p * lightCount + l];
      c = blocker < options.contactDistance ? PixelClass::FalseLightContact : PixelClass::FalseLightOther;
    }
    result.pixelClass[p] = c;
    switch (c) {
      case PixelClass::CorrectLit: ++counts.correctLit; break;
      case PixelClass::CorrectShadowed: ++counts.correctShadowed; break;
      case PixelClass::FalseShadowAcne: ++counts.falseShadowAcne; break;
      case PixelClass::FalseShadowOther: ++counts.falseShadowOther; break;
      case PixelClass::FalseLightContact: ++counts.falseLightContact; break;
      default: ++counts.falseLightOther; break;
    }

    // Step 3: the aliasing tag.
    if (isFalse(c) && result.nearBoundary[p]) {
      if (truthLit) ++counts.falseShadowAliasing;
      else ++counts.falseLightAliasing;
    }

    // Step 4: the stencil count, modulo 256 as the 8-bit stencil wraps.
    if (options.expectedStencil) {
      const int expected = options.expectedStencil(truth, p);
      const int difference = int(int8_t(uint8_t(unsigned(frame.stencil[p]) - unsigned(expected))));
      ++result.stencilErrorHistogram[difference];
      if (difference != 0) {
        ++result.stencilCountErrors;
        result.stencilCountErrorsAtEdges += edges[p];
        result.stencilErrors.push_back({p, int(frame.stencil[p]), expected, edges[p] != 0});
      }
      if (expected != 0 && expected % 256 == 0) {
        ++result.stencilWrappedToZero;
        result.stencilWrappedToZeroPixels.push_back(p);
      }
    }
  }
  if (counts.counted) {
    result.visibilityMae = absSum / double(counts.counted);
    result.visibilityRms = std::sqrt(squareSum / double(counts.counted));
  }
  return result;
}

}  // namespace sl::report
