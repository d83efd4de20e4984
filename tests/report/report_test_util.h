// Hand-made frames and truths for the report tests: a W x H floor (y = 0),
// every pixel covered, lit by one directional light straight down, so that
// every figure can be counted by hand from the masks.
#pragma once

#include <functional>

#include "pipeline/frame.h"
#include "pipeline/scene.h"
#include "pipeline/truth/ground_truth.h"

namespace sl::report::test {

using Mask = std::function<bool(int x, int y)>;  // true = shadowed

inline std::vector<Light> downLight() {
  Light light;
  light.type = Light::Type::Directional;
  light.direction = {0.0f, -1.0f, 0.0f};
  return {light};
}

// The technique's frame: pixel (x, y) sees the floor point (x, 0, y) with
// normal +Y, shadowed where `shadowed` says so.
inline Frame makeFrame(int width, int height, const Mask& shadowed) {
  Frame frame;
  frame.width = width;
  frame.height = height;
  frame.lightCount = 1;
  const size_t pixels = size_t(width) * size_t(height);
  frame.color.assign(pixels, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  frame.depth.assign(pixels, 0.5f);
  frame.stencil.assign(pixels, 0);
  frame.visibility.resize(pixels);
  frame.position.resize(pixels);
  frame.normal.assign(pixels, glm::vec4(0.0f, 1.0f, 0.0f, 1.0f));
  frame.meshId.assign(pixels, 0);
  frame.primitiveId.resize(pixels);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = size_t(y) * size_t(width) + size_t(x);
      frame.position[p] = glm::vec4(float(x), 0.0f, float(y), 1.0f);
      frame.visibility[p] = shadowed(x, y) ? 0.0f : 1.0f;
      frame.primitiveId[p] = int32_t(p);
    }
  }
  return frame;
}

// The truth for that frame: shadowed where `shadowed` says so, the occluder
// at `blockerDistance(x, y)` (world units) from the point.
inline truth::TruthFrame makeTruth(int width, int height, const Mask& shadowed,
                                   const std::function<float(int, int)>& blockerDistance = {}) {
  truth::TruthFrame truth = truth::TruthFrame::allLit(width, height, 1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = size_t(y) * size_t(width) + size_t(x);
      const bool dark = shadowed(x, y);
      truth.visibility[p] = dark ? 0.0f : 1.0f;
      if (dark) {
        truth.blockerMesh[p] = 1;
        truth.blockerPrimitive[p] = 0;
        truth.blockerDistance[p] = blockerDistance ? blockerDistance(x, y) : 1.0f;
        truth.crossingsLightFacing[p] = truth.crossingsAwayFacing[p] = 1;
      }
    }
  }
  return truth;
}

}  // namespace sl::report::test
