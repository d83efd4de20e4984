// Measurements of cascaded-shadow-map (techniques/cascaded_shadow_map.h),
// for tests and for `shadowlab cascades`.
//
// Texels per pixel: for each cascade, over the covered pixels it shades, the
// median of (world size of one screen pixel at the point) / (world size of
// one map texel of the cascade), where a screen pixel at view depth d spans
// 2 d tan(fovY / 2) / height world units across the viewing direction. A
// linear ratio: 1 means one texel per pixel; below 1 a texel covers several
// pixels (blocky shadow edges). Perspective aliasing only: the surface's
// slant to the camera and to the light (projective aliasing) is left out.
//
// Camera motion: a path of cameras (a translation and/or a pan per frame);
// for each step from frame k - 1 to frame k, the fraction of pixels covered
// in both frames whose visibility changed (this includes the image's own
// motion over shadow edges), and the fraction of frame 0's visible points
// whose visibility, evaluated at the same world point with frame k's
// cascades, changed: in a static scene the true shadow at a world point
// never changes, so this second figure is pure shimmer.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "pipeline/frame.h"
#include "techniques/cascaded_shadow_map.h"

namespace sl {

struct CascadeSampling {
  int64_t pixels = 0;                 // covered pixels the cascade shades (chooseCascade's first)
  float texelWorldSize = 0.0f;        // world units
  float medianTexelsPerPixel = 0.0f;  // 0 when the cascade shades no pixel
};
std::vector<CascadeSampling> texelsPerPixel(const Frame& frame, const CascadeCamera& camera,
                                            const CascadedShadow& shadow);
// The same median over every covered pixel for one map of that texel size
// (shadow-map's, say), for comparison.
float medianTexelsPerPixel(const Frame& frame, const CascadeCamera& camera, float texelWorldSize);

// frames cameras: the start, then each moved by translateWorld and turned
// by panRadians about its up vector (through the eye) relative to the last.
std::vector<Camera> cameraPath(const Camera& start, int frames, const glm::vec3& translateWorld, float panRadians);

// Pixels covered in both frames (1) or not (0).
std::vector<uint8_t> coveredInBoth(const Frame& before, const Frame& after);
// The fraction of pixels with counted[p] != 0 whose visibility of `light`
// differs between the two (pixel-major, lightCount per pixel).
double changedFraction(std::span<const float> before, std::span<const float> after, std::span<const uint8_t> counted,
                       int lightCount, int light);

struct MotionFigures {
  std::vector<double> pixelsChanged;       // per step
  std::vector<double> worldPointsChanged;  // per step
  double meanPixelsChanged() const;
  double meanWorldPointsChanged() const;
};

// Renders cascaded-shadow-map with `parameters` from every camera of the
// path (the request's lights and size) and measures the light's changes.
// onFrame, when given, sees each rendered frame with its request.
using MotionFrameHook = std::function<void(const FrameRequest& request, const Frame& frame)>;
MotionFigures measureCameraMotion(RenderContext& context, const FrameRequest& start, const ParameterSet& parameters,
                                  int light, std::span<const Camera> path, const MotionFrameHook& onFrame = {});

}  // namespace sl
