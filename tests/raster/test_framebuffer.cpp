// Framebuffer limits (framebuffer.h: sides in [1, kMaxFramebufferSide],
// color targets in [0, kMaxColorTargets]) and plane layout.
#include <gtest/gtest.h>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

FramebufferDesc desc(int w, int h, int targets = 1) {
  FramebufferDesc d;
  d.width = w;
  d.height = h;
  d.colorTargets = targets;
  return d;
}

TEST(FramebufferLimits, RejectsBadSides) {
  for (auto [w, h] : {std::pair{0, 1}, {1, 0}, {0, 0}, {-1, 8}, {8, -1}, {-16384, 4},
                      {kMaxFramebufferSide + 1, 1}, {1, kMaxFramebufferSide + 1}}) {
    EXPECT_THROW(Framebuffer{desc(w, h, 0)}, FramebufferError) << w << "x" << h;
  }
}

TEST(FramebufferLimits, RejectsBadColorTargetCounts) {
  EXPECT_THROW(Framebuffer{desc(4, 4, -1)}, FramebufferError);
  EXPECT_THROW(Framebuffer{desc(4, 4, kMaxColorTargets + 1)}, FramebufferError);
  EXPECT_NO_THROW(Framebuffer{desc(4, 4, 0)});
  EXPECT_NO_THROW(Framebuffer{desc(4, 4, kMaxColorTargets)});
}

TEST(FramebufferLimits, ErrorIsAnInvalidArgument) {
  try {
    Framebuffer fb(desc(kMaxFramebufferSide + 1, 1));
    FAIL() << "no throw";
  } catch (const std::invalid_argument&) {
  }
}

TEST(FramebufferLimits, LargestSidesWork) {
  Framebuffer wide(desc(kMaxFramebufferSide, 1));
  EXPECT_EQ(wide.width(), 16384);
  EXPECT_EQ(wide.height(), 1);
  EXPECT_EQ(wide.color(0).size(), 16384u);
  EXPECT_EQ(wide.depth().size(), 16384u);
  EXPECT_EQ(wide.stencil().size(), 16384u);
  Framebuffer tall(desc(1, kMaxFramebufferSide, 0));
  EXPECT_EQ(tall.height(), 16384);
  EXPECT_EQ(tall.colorTargetCount(), 0);
}

// A full-screen draw reaches every pixel of the extreme shapes.
TEST(FramebufferLimits, DrawIntoLargestSides) {
  for (auto [w, h] : {std::pair{kMaxFramebufferSide, 1}, {1, kMaxFramebufferSide}}) {
    Rasterizer rast;
    FramebufferDesc d = desc(w, h, 0);
    d.depth = false;
    Framebuffer fb(d);
    clearAll(rast, fb);
    drawTriangles(rast, fb, countingState(), fullScreenTriangle());
    EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(size_t(w) * h, 1))) << w << "x" << h;
  }
}

TEST(FramebufferLayout, PlanesPresentAsRequested) {
  FramebufferDesc d = desc(5, 3, 2);
  d.depth = false;
  Framebuffer fb(d);
  EXPECT_FALSE(fb.hasDepth());
  EXPECT_TRUE(fb.hasStencil());
  EXPECT_EQ(fb.colorTargetCount(), 2);
  EXPECT_EQ(fb.pixelIndex(4, 2), 14u) << "row-major";
  d.depth = true;
  d.stencil = false;
  Framebuffer fb2(d);
  EXPECT_TRUE(fb2.hasDepth());
  EXPECT_FALSE(fb2.hasStencil());
}

// Row 0 is the top of the image: NDC y = +1 (conventions.h).
TEST(FramebufferLayout, RowZeroIsTop) {
  static_assert(kRowZeroIsTop);
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(8, 8, 0);
  clearAll(rast, fb);
  // The upper half in NDC: y in [0, 1] -> image rows 0..3.
  drawTriangles(rast, fb, countingState(),
                {{-1, 0, 0, 1}, {1, 0, 0, 1}, {1, 1, 0, 1}, {-1, 0, 0, 1}, {1, 1, 0, 1}, {-1, 1, 0, 1}});
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(stencilAt(fb, x, y), y < 4 ? 1 : 0) << x << "," << y;
}

}  // namespace
}  // namespace sl::raster::test
