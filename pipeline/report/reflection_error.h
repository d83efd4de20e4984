// A reflection technique judged against the truth's mirror rays: on every
// mirror pixel, the technique's Frame::reflection against the truth's
// reflectionColor (pipeline/truth/ground_truth.h), both linear RGB of the
// same shading function, so that a difference is the technique's alone.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "pipeline/frame.h"
#include "pipeline/image_io.h"
#include "pipeline/report/report_images.h"
#include "pipeline/truth/ground_truth.h"

namespace sl::report {

// Off by more than this in some channel (linear [0, 1]): a visibly wrong
// mirror pixel, about 5 sRGB steps of 255 in mid-grey.
inline constexpr double kDefaultReflectionThreshold = 0.05;

struct ReflectionError {
  int64_t mirrorPixels = 0;  // judged: a reflection on both sides, primary rays agreeing
  double rms = 0.0;          // over every channel of every judged pixel, linear
  double mae = 0.0;
  double maxError = 0.0;     // the largest channel difference
  double threshold = kDefaultReflectionThreshold;
  int64_t overThreshold = 0;  // pixels with a channel off by more than the threshold
  double overPercent() const { return mirrorPixels ? 100.0 * double(overThreshold) / double(mirrorPixels) : 0.0; }
  bool operator==(const ReflectionError&) const = default;
};

// nullopt when the frame holds no reflection (not a reflection technique)
// or the truth traced none.
std::optional<ReflectionError> reflectionErrorOf(const Frame& frame, const truth::TruthFrame& truth,
                                                 double threshold = kDefaultReflectionThreshold);

// Per pixel: the largest channel difference on judged mirror pixels, -1
// elsewhere.
std::vector<float> reflectionErrorPerPixel(const Frame& frame, const truth::TruthFrame& truth);

// The error per mirror pixel in bands of the threshold (reflectionLegend()),
// every other pixel the technique's image dimmed grey.
ImageRgba8 reflectionErrorMap(const std::vector<float>& error, double threshold, const ImageRgba8& techniqueImage);
std::vector<LegendEntry> reflectionLegend();

// What the mirror pixels reflect, as 8-bit sRGB, every other pixel black:
// the technique's Frame::reflection or the truth's reflectionColor.
ImageRgba8 reflectionImage(const std::vector<glm::vec4>& reflection, int width, int height);

}  // namespace sl::report
