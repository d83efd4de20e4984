// --debug-pixel: the trace names every triangle whose bounds hold the pixel,
// says which covers it (with the exact edge values), shows the buffers
// before and after, and changes nothing in the output.
#include <gtest/gtest.h>

#include <cstring>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

// Two triangles splitting a square along its diagonal; pixel (2, 5) lies
// below the diagonal from the top-left to the bottom-right corner.
std::vector<glm::vec4> square(int width, int height) {
  const glm::vec4 a = clipFromImage(0, 0, 0, width, height), b = clipFromImage(8, 0, 0, width, height),
                  c = clipFromImage(8, 8, 0, width, height), d = clipFromImage(0, 8, 0, width, height);
  return {a, c, b, a, d, c};
}

TEST(DebugPixel, TracesCoverageAndStencilWithoutChangingTheOutput) {
  RasterConfig traced{1, 8};
  traced.debugPixelX = 2;
  traced.debugPixelY = 5;
  Rasterizer tracing(traced), plain(RasterConfig{1, 8});
  Framebuffer a = makeFramebuffer(8, 8), b = makeFramebuffer(8, 8);
  drawTriangles(tracing, a, countingState(), square(8, 8));
  drawTriangles(plain, b, countingState(), square(8, 8));
  EXPECT_EQ(a.stencil(), b.stencil());
  EXPECT_EQ(std::memcmp(a.color(0).data(), b.color(0).data(), a.color(0).size() * sizeof(glm::vec4)), 0);

  const auto& log = tracing.debugLog();
  ASSERT_EQ(log.size(), 3u) << "a header and one line per triangle";
  EXPECT_NE(log[0].find("pixel (2, 5)"), std::string::npos);
  int covered = 0;
  for (size_t i = 1; i < log.size(); ++i) {
    if (log[i].find("not covered") == std::string::npos) {
      ++covered;
      EXPECT_NE(log[i].find("primitive 1"), std::string::npos) << log[i];
      EXPECT_NE(log[i].find("stencil 0 -> 1"), std::string::npos) << log[i];
    } else {
      EXPECT_NE(log[i].find("primitive 0"), std::string::npos) << log[i];
    }
  }
  EXPECT_EQ(covered, 1) << "exactly one of two triangles sharing an edge covers the pixel";
  EXPECT_EQ(a.stencil()[a.pixelIndex(2, 5)], 1);
}

TEST(DebugPixel, OffByDefault) {
  Rasterizer rast(RasterConfig{1, 8});
  Framebuffer fb = makeFramebuffer(8, 8);
  drawTriangles(rast, fb, countingState(), square(8, 8));
  EXPECT_TRUE(rast.debugLog().empty());
}

}  // namespace
}  // namespace sl::raster::test
