#include "pipeline/report/reflection_error.h"

#include <algorithm>
#include <cmath>

namespace sl::report {

namespace {

bool judged(const Frame& frame, const truth::TruthFrame& truth, size_t p) {
  return frame.reflection[p].w > 0.0f && truth.reflectionColor[p].w > 0.0f &&
         !(p < truth.primaryMismatch.size() && truth.primaryMismatch[p]);
}

bool comparable(const Frame& frame, const truth::TruthFrame& truth) {
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  return frame.reflection.size() == pixels && truth.reflectionColor.size() == pixels;
}

}  // namespace

std::vector<float> reflectionErrorPerPixel(const Frame& frame, const truth::TruthFrame& truth) {
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  std::vector<float> error(pixels, -1.0f);
  if (!comparable(frame, truth)) return error;
  for (size_t p = 0; p < pixels; ++p) {
    if (!judged(frame, truth, p)) continue;
    const glm::vec3 d = glm::abs(glm::vec3(frame.reflection[p]) - glm::vec3(truth.reflectionColor[p]));
    error[p] = std::max({d.x, d.y, d.z});
  }
  return error;
}

std::optional<ReflectionError> reflectionErrorOf(const Frame& frame, const truth::TruthFrame& truth,
                                                 double threshold) {
  if (!comparable(frame, truth)) return std::nullopt;
  ReflectionError e;
  e.threshold = threshold;
  double squares = 0.0, absolutes = 0.0;
  for (size_t p = 0; p < frame.reflection.size(); ++p) {
    if (!judged(frame, truth, p)) continue;
    ++e.mirrorPixels;
    double largest = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(double(frame.reflection[p][c]) - double(truth.reflectionColor[p][c]));
      squares += d * d;
      absolutes += d;
      largest = std::max(largest, d);
    }
    e.maxError = std::max(e.maxError, largest);
    if (largest > threshold) ++e.overThreshold;
  }
  if (e.mirrorPixels > 0) {
    const double samples = 3.0 * double(e.mirrorPixels);
    e.rms = std::sqrt(squares / samples);
    e.mae = absolutes / samples;
  }
  return e;
}

std::vector<LegendEntry> reflectionLegend() {
  return {{"below a quarter of the threshold", 40, 170, 60},
          {"below the threshold", 230, 200, 40},
          {"up to 4 x the threshold", 240, 120, 30},
          {"more than 4 x the threshold", 220, 30, 30}};
}

ImageRgba8 reflectionErrorMap(const std::vector<float>& error, double threshold, const ImageRgba8& techniqueImage) {
  ImageRgba8 map = techniqueImage;
  const std::vector<LegendEntry> legend = reflectionLegend();
  for (size_t p = 0; p < error.size() && 4 * p + 3 < map.rgba.size(); ++p) {
    uint8_t* px = &map.rgba[4 * p];
    if (error[p] < 0.0f) {
      const uint8_t grey = uint8_t((int(px[0]) + int(px[1]) + int(px[2])) / 9);  // dimmed to a third
      px[0] = px[1] = px[2] = grey;
      continue;
    }
    const double e = double(error[p]);
    const LegendEntry& band = e < 0.25 * threshold ? legend[0]
                              : e <= threshold     ? legend[1]
                              : e <= 4 * threshold ? legend[2]
                                                   : legend[3];
    px[0] = band.r;
    px[1] = band.g;
    px[2] = band.b;
  }
  return map;
}

ImageRgba8 reflectionImage(const std::vector<glm::vec4>& reflection, int width, int height) {
  std::vector<glm::vec4> shown(reflection.size());
  for (size_t p = 0; p < reflection.size(); ++p)
    shown[p] = reflection[p].w > 0.0f ? glm::vec4(glm::vec3(reflection[p]), 1.0f) : glm::vec4(0, 0, 0, 1);
  return srgbImage(shown, width, height);
}

}  // namespace sl::report
