#include "techniques/cascade_measure.h"

#include <algorithm>
#include <numeric>

#include <glm/gtc/matrix_transform.hpp>

namespace sl {

namespace {

// The lower middle value (the median for an odd count); 0 for none.
float median(std::vector<float>& values) {
  if (values.empty()) return 0.0f;
  const auto middle = values.begin() + std::ptrdiff_t((values.size() - 1) / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// World size of one screen pixel at the point, across the view.
float pixelWorldSize(const Frame& frame, const CascadeCamera& camera, size_t p) {
  return camera.viewDepth(glm::vec3(frame.position[p])) * 2.0f * camera.tanHalfFovY / float(frame.height);
}

}  // namespace

std::vector<CascadeSampling> texelsPerPixel(const Frame& frame, const CascadeCamera& camera,
                                            const CascadedShadow& shadow) {
  // Each pixel's ratio, gathered per cascade.
  std::vector<std::vector<float>> ratios(size_t(shadow.cascadeCount()));
  const std::vector<int> index = cascadeIndexPerPixel(frame, camera, shadow.splits());
  for (size_t p = 0; p < index.size(); ++p) {
    if (index[p] < 0) continue;
    ratios[size_t(index[p])].push_back(pixelWorldSize(frame, camera, p) / shadow.map(index[p]).view.texelWorldSize);
  }
  std::vector<CascadeSampling> sampling(ratios.size());
  for (size_t c = 0; c < ratios.size(); ++c) {
    sampling[c].pixels = int64_t(ratios[c].size());
    sampling[c].texelWorldSize = shadow.map(int(c)).view.texelWorldSize;
    sampling[c].medianTexelsPerPixel = median(ratios[c]);
  }
  return sampling;
}

float medianTexelsPerPixel(const Frame& frame, const CascadeCamera& camera, float texelWorldSize) {
  std::vector<float> ratios;
  for (size_t p = 0; p < frame.position.size(); ++p) {
    if (frame.position[p].w > 0.0f) ratios.push_back(pixelWorldSize(frame, camera, p) / texelWorldSize);
  }
  return median(ratios);
}

std::vector<Camera> cameraPath(const Camera& start, int frames, const glm::vec3& translateWorld, float panRadians) {
  std::vector<Camera> path;
  Camera camera = start;
  for (int k = 0; k < frames; ++k) {
    path.push_back(camera);
    // Turn the viewing direction about the up vector, then move eye and target.
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), panRadians, glm::normalize(camera.up));
    camera.target = camera.eye + glm::vec3(turn * glm::vec4(camera.target - camera.eye, 0.0f));
    camera.eye += translateWorld;
    camera.target += translateWorld;
  }
  return path;
}

std::vector<uint8_t> coveredInBoth(const Frame& before, const Frame& after) {
  std::vector<uint8_t> both(before.position.size(), 0);
  for (size_t p = 0; p < both.size(); ++p) both[p] = before.position[p].w > 0.0f && after.position[p].w > 0.0f;
  return both;
}

double changedFraction(std::span<const float> before, std::span<const float> after, std::span<const uint8_t> counted,
                       int lightCount, int light) {
  int64_t total = 0, changed = 0;
  for (size_t p = 0; p < counted.size(); ++p) {
    if (!counted[p]) continue;
    const size_t i = p * size_t(lightCount) + size_t(light);
    ++total;
    changed += before[i] != after[i];
  }
  return total ? double(changed) / double(total) : 0.0;
}

double MotionFigures::meanPixelsChanged() const {
  return pixelsChanged.empty() ? 0.0
                               : std::accumulate(pixelsChanged.begin(), pixelsChanged.end(), 0.0) /
                                     double(pixelsChanged.size());
}

double MotionFigures::meanWorldPointsChanged() const {
  return worldPointsChanged.empty() ? 0.0
                                    : std::accumulate(worldPointsChanged.begin(), worldPointsChanged.end(), 0.0) /
                                          double(worldPointsChanged.size());
}

MotionFigures measureCameraMotion(RenderContext& context, const FrameRequest& start, const ParameterSet& parameters,
                                  int light, std::span<const Camera> path, const MotionFrameHook& onFrame) {
  const CascadedShadowMapTechnique technique;
  const CascadeSettings settings = cascadeSettings(parameters);
  const std::vector<DrawItem> items = makeDrawList(*start.scene);
  const int lightCount = int(start.lights.size());
  MotionFigures figures;
  Frame first, previous, frame;
  std::vector<float> previousAtPoints, atPoints;
  CascadedShadow shadow;
  for (size_t k = 0; k < path.size(); ++k) {
    FrameRequest request = start;
    request.camera = path[k];
    technique.render(context, request, parameters, frame);
    if (onFrame) onFrame(request, frame);
    if (k == 0) first = frame;

    // Frame 0's visible points, seen through this frame's cascades.
    shadow.build(context, items, request, start.lights[size_t(light)], settings, false);
    atPoints.assign(first.position.size(), 1.0f);
    context.rasterizer.parallelFor(first.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(first.width), end = p + size_t(first.width); p < end; ++p) {
        if (first.position[p].w > 0.0f)
          atPoints[p] = shadow.visibility(glm::vec3(first.position[p]), glm::vec3(first.normal[p]));
      }
    });

    if (k > 0) {
      figures.pixelsChanged.push_back(
          changedFraction(previous.visibility, frame.visibility, coveredInBoth(previous, frame), lightCount, light));
      figures.worldPointsChanged.push_back(
          changedFraction(previousAtPoints, atPoints, coveredInBoth(first, first), 1, 0));
    }
    std::swap(previous, frame);
    std::swap(previousAtPoints, atPoints);
  }
  return figures;
}

}  // namespace sl
