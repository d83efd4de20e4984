// Stencil test and stencil update (GL 4.5 §17.3.5, Table 17.2).
//
// Most tests use a 16x16 framebuffer whose stencil plane holds the pixel's
// index (0..255), so one full-screen draw checks a function or an operation
// against every possible stored value, saturation and wrap included.
#include <gtest/gtest.h>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kSide = 16;  // kSide * kSide == 256 stored values

Framebuffer makeIndexedStencilFramebuffer(Rasterizer& rast) {
  Framebuffer fb = makeFramebuffer(kSide, kSide);
  clearAll(rast, fb);
  for (size_t k = 0; k < fb.stencil().size(); ++k) fb.stencil()[k] = uint8_t(k);
  return fb;
}

RenderState stencilOnly(const StencilFace& face) {
  RenderState s;
  s.stencil.enabled = true;
  s.stencil.front = face;
  s.stencil.back = face;
  return s;
}

// ---------------------------------------------------------------------------
// Comparison functions: (ref & readMask) FUNC (stored & readMask).
// ---------------------------------------------------------------------------

class StencilCompare : public ::testing::TestWithParam<CompareFunc> {};

TEST_P(StencilCompare, RefAndMaskAgainstEveryStoredValue) {
  const CompareFunc func = GetParam();
  Rasterizer rast;
  const uint8_t refs[] = {0x00, 0x01, 0x37, 0x5A, 0x80, 0xFF};
  const uint8_t masks[] = {0xFF, 0x0F, 0xF0, 0x00, 0x81};
  for (uint8_t ref : refs) {
    for (uint8_t mask : masks) {
      SCOPED_TRACE(testing::Message() << name(func) << " ref " << int(ref) << " mask " << int(mask));
      Framebuffer fb = makeIndexedStencilFramebuffer(rast);
      StencilFace face;
      face.func = func;
      face.ref = ref;
      face.readMask = mask;
      face.stencilFail = StencilOp::Invert;   // failing pixels: ~stored
      face.depthPass = StencilOp::IncrWrap;   // passing pixels: stored + 1
      drawTriangles(rast, fb, stencilOnly(face), fullScreenTriangle(), glm::vec4(1.0f));

      std::vector<uint8_t> expectedStencil(256), expectedColor(256);
      for (int stored = 0; stored < 256; ++stored) {
        const bool pass = comparePasses<int>(func, ref & mask, stored & mask);
        expectedColor[stored] = pass ? 1 : 0;
        expectedStencil[stored] = pass ? uint8_t(stored + 1) : uint8_t(~stored);
      }
      EXPECT_TRUE(samePlane(colorMaskPlane(fb), expectedColor, kSide, kSide)) << "color written iff pass";
      EXPECT_TRUE(stencilEquals(fb, expectedStencil));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFuncs, StencilCompare, ::testing::ValuesIn(kAllCompareFuncs),
                         [](const auto& info) { return std::string(name(info.param)); });

// ---------------------------------------------------------------------------
// Operations for each outcome (sfail, dpfail, dppass).
// ---------------------------------------------------------------------------

enum class Outcome { StencilFail, DepthFail, DepthPass, PassWithoutDepthTest };
const char* outcomeName(Outcome o) {
  static const char* n[] = {"StencilFail", "DepthFail", "DepthPass", "PassWithoutDepthTest"};
  return n[int(o)];
}

// A state whose every fragment takes the given outcome, with `op` on that
// outcome's slot and a clearly different op on the two other slots, so that
// taking the wrong slot shows.
RenderState stateForOutcome(Outcome outcome, StencilOp op, uint8_t ref, uint8_t writeMask) {
  const StencilOp other = op == StencilOp::Invert ? StencilOp::Zero : StencilOp::Invert;
  StencilFace face;
  face.ref = ref;
  face.writeMask = writeMask;
  face.stencilFail = face.depthFail = face.depthPass = other;
  RenderState s;
  s.stencil.enabled = true;
  switch (outcome) {
    case Outcome::StencilFail:
      face.func = CompareFunc::Never;
      face.stencilFail = op;
      s.depth.testEnabled = true;
      s.depth.func = CompareFunc::Always;
      break;
    case Outcome::DepthFail:
      face.func = CompareFunc::Always;
      face.depthFail = op;
      s.depth.testEnabled = true;
      s.depth.func = CompareFunc::Never;
      break;
    case Outcome::DepthPass:
      face.func = CompareFunc::Always;
      face.depthPass = op;
      s.depth.testEnabled = true;
      s.depth.func = CompareFunc::Always;
      break;
    case Outcome::PassWithoutDepthTest:
      face.func = CompareFunc::Always;
      face.depthPass = op;
      break;
  }
  s.stencil.front = face;
  s.stencil.back = face;
  return s;
}

constexpr std::array<Outcome, 4> kAllOutcomes = {Outcome::StencilFail, Outcome::DepthFail, Outcome::DepthPass,
                                                 Outcome::PassWithoutDepthTest};

class StencilOperation : public ::testing::TestWithParam<StencilOp> {};

TEST_P(StencilOperation, AppliedToEveryStoredValueForEachOutcome) {
  const StencilOp op = GetParam();
  Rasterizer rast;
  const uint8_t ref = 0x5A;
  for (Outcome outcome : kAllOutcomes) {
    for (bool ccw : {true, false}) {  // front and back state are identical here
      SCOPED_TRACE(testing::Message() << name(op) << " on " << outcomeName(outcome) << (ccw ? ", front" : ", back"));
      Framebuffer fb = makeIndexedStencilFramebuffer(rast);
      drawTriangles(rast, fb, stateForOutcome(outcome, op, ref, 0xFF), fullScreenTriangle(ccw));
      std::vector<uint8_t> expected(256);
      for (int stored = 0; stored < 256; ++stored) expected[stored] = applyStencilOp(op, uint8_t(stored), ref);
      EXPECT_TRUE(stencilEquals(fb, expected));
    }
  }
}

TEST_P(StencilOperation, WriteMaskSelectsBitsForEachOutcome) {
  const StencilOp op = GetParam();
  Rasterizer rast;
  const uint8_t ref = 0xC3;
  for (Outcome outcome : kAllOutcomes) {
    for (uint8_t writeMask : {uint8_t(0x00), uint8_t(0x0F), uint8_t(0xF0), uint8_t(0xA5), uint8_t(0x01)}) {
      SCOPED_TRACE(testing::Message() << name(op) << " on " << outcomeName(outcome) << ", writeMask " << int(writeMask));
      Framebuffer fb = makeIndexedStencilFramebuffer(rast);
      drawTriangles(rast, fb, stateForOutcome(outcome, op, ref, writeMask), fullScreenTriangle());
      std::vector<uint8_t> expected(256);
      for (int stored = 0; stored < 256; ++stored)
        expected[stored] = applyStencilOp(op, uint8_t(stored), ref, writeMask);
      EXPECT_TRUE(stencilEquals(fb, expected));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllOps, StencilOperation, ::testing::ValuesIn(kAllStencilOps),
                         [](const auto& info) { return std::string(name(info.param)); });

// ---------------------------------------------------------------------------
// Saturation and wrap over many queued draws (order within the queue).
// ---------------------------------------------------------------------------

uint8_t stencilAfterDraws(StencilOp op, uint8_t start, int draws) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(4, 4, 0);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f, start);
  StencilFace face;
  face.depthPass = op;
  for (int k = 0; k < draws; ++k) submitTriangles(rast, fb, stencilOnly(face), fullScreenTriangle());
  rast.finish();
  for (uint8_t v : fb.stencil())
    if (v != fb.stencil()[0]) return 0xEE;  // not uniform: reported as a mismatch below
  return fb.stencil()[0];
}

TEST(StencilSaturation, IncrStopsAt255) {
  EXPECT_EQ(stencilAfterDraws(StencilOp::Incr, 0, 300), 255);
  EXPECT_EQ(stencilAfterDraws(StencilOp::Incr, 250, 5), 255);
  EXPECT_EQ(stencilAfterDraws(StencilOp::Incr, 250, 4), 254);
}

TEST(StencilSaturation, DecrStopsAt0) {
  EXPECT_EQ(stencilAfterDraws(StencilOp::Decr, 255, 300), 0);
  EXPECT_EQ(stencilAfterDraws(StencilOp::Decr, 3, 3), 0);
  EXPECT_EQ(stencilAfterDraws(StencilOp::Decr, 3, 2), 1);
}

TEST(StencilWrap, IncrWrapIsModulo256) {
  EXPECT_EQ(stencilAfterDraws(StencilOp::IncrWrap, 0, 256), 0);
  EXPECT_EQ(stencilAfterDraws(StencilOp::IncrWrap, 0, 257), 1);
  EXPECT_EQ(stencilAfterDraws(StencilOp::IncrWrap, 255, 1), 0);
}

TEST(StencilWrap, DecrWrapIsModulo256) {
  EXPECT_EQ(stencilAfterDraws(StencilOp::DecrWrap, 0, 1), 255);
  EXPECT_EQ(stencilAfterDraws(StencilOp::DecrWrap, 0, 256), 0);
  EXPECT_EQ(stencilAfterDraws(StencilOp::DecrWrap, 1, 3), 254);
}

TEST(StencilInvert, TwiceRestores) {
  EXPECT_EQ(stencilAfterDraws(StencilOp::Invert, 0x3C, 1), 0xC3);
  EXPECT_EQ(stencilAfterDraws(StencilOp::Invert, 0x3C, 2), 0x3C);
}

// REPLACE stores the full reference value: the read mask only affects the
// comparison, the write mask only which bits are stored.
TEST(StencilReplace, ReadMaskDoesNotMaskTheReplacedValue) {
  Rasterizer rast;
  Framebuffer fb = makeIndexedStencilFramebuffer(rast);
  StencilFace face;
  face.ref = 0x5A;
  face.readMask = 0x0F;
  face.depthPass = StencilOp::Replace;
  drawTriangles(rast, fb, stencilOnly(face), fullScreenTriangle());
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(256, 0x5A)));
}

TEST(StencilReplace, WriteMaskKeepsUnmaskedBits) {
  Rasterizer rast;
  Framebuffer fb = makeIndexedStencilFramebuffer(rast);
  StencilFace face;
  face.ref = 0xFF;
  face.writeMask = 0x3C;
  face.depthPass = StencilOp::Replace;
  drawTriangles(rast, fb, stencilOnly(face), fullScreenTriangle());
  std::vector<uint8_t> expected(256);
  for (int old = 0; old < 256; ++old) expected[old] = uint8_t((old & ~0x3C) | (0xFF & 0x3C));
  EXPECT_TRUE(stencilEquals(fb, expected));
}

// ---------------------------------------------------------------------------
// Front and back state chosen by facing (GL 4.5 §17.3.5).
// ---------------------------------------------------------------------------

// Two triangles in one draw: one counter-clockwise in window coordinates in
// the left half, one clockwise in the right half.
struct TwoFacings {
  static constexpr int kW = 32, kH = 16;
  std::array<FixedPoint, 3> left = {fx(1, 0, 1, 0), fx(14, 0, 2, 0), fx(2, 0, 15, 0)};
  std::array<FixedPoint, 3> right = {fx(17, 0, 1, 0), fx(31, 0, 1, 0), fx(30, 0, 14, 0)};
  TwoFacings() {
    orient(left, /*ccwInWindow=*/true);
    orient(right, /*ccwInWindow=*/false);
  }
  std::vector<glm::vec4> clip() const {
    std::vector<glm::vec4> v;
    for (const auto& t : {left, right})
      for (const FixedPoint& p : t) v.push_back(clipFromFixed(p, kW, kH));
    return v;
  }
  // Expected per pixel: the value for the CCW triangle, for the CW one, else `outside`.
  std::vector<uint8_t> expected(uint8_t ccwValue, uint8_t cwValue, uint8_t outside) const {
    std::vector<uint8_t> e(kW * kH, outside);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (coversTopLeft(left, x, y)) e[y * kW + x] = ccwValue;
        if (coversTopLeft(right, x, y)) e[y * kW + x] = cwValue;
      }
    return e;
  }
};

RenderState frontBackReplaceState(FrontFace frontFace) {
  RenderState s;
  s.cull.frontFace = frontFace;  // facing only: culling stays disabled
  s.stencil.enabled = true;
  s.stencil.front.ref = 0x11;
  s.stencil.front.depthPass = StencilOp::Replace;
  s.stencil.back.ref = 0x22;
  s.stencil.back.depthPass = StencilOp::Replace;
  return s;
}

TEST(StencilFacing, FrontAndBackStateByWindingCounterClockwiseFront) {
  Rasterizer rast;
  TwoFacings scene;
  Framebuffer fb = makeFramebuffer(scene.kW, scene.kH);
  clearAll(rast, fb);
  drawTriangles(rast, fb, frontBackReplaceState(FrontFace::CounterClockwise), scene.clip());
  EXPECT_TRUE(stencilEquals(fb, scene.expected(0x11, 0x22, 0)));
}

TEST(StencilFacing, FrontAndBackStateByWindingClockwiseFront) {
  Rasterizer rast;
  TwoFacings scene;
  Framebuffer fb = makeFramebuffer(scene.kW, scene.kH);
  clearAll(rast, fb);
  drawTriangles(rast, fb, frontBackReplaceState(FrontFace::Clockwise), scene.clip());
  EXPECT_TRUE(stencilEquals(fb, scene.expected(0x22, 0x11, 0)));
}

// Different comparison per face: front NEVER (with sfail INVERT), back
// ALWAYS with INCR; stored 7 everywhere.
TEST(StencilFacing, FrontAndBackFunctionsAreSeparate) {
  for (FrontFace frontFace : {FrontFace::CounterClockwise, FrontFace::Clockwise}) {
    Rasterizer rast;
    TwoFacings scene;
    Framebuffer fb = makeFramebuffer(scene.kW, scene.kH);
    clearAll(rast, fb, glm::vec4(0.0f), 1.0f, 7);
    RenderState s;
    s.cull.frontFace = frontFace;
    s.stencil.enabled = true;
    s.stencil.front.func = CompareFunc::Never;
    s.stencil.front.stencilFail = StencilOp::Invert;
    s.stencil.front.depthPass = StencilOp::Zero;
    s.stencil.back.func = CompareFunc::Always;
    s.stencil.back.stencilFail = StencilOp::Zero;
    s.stencil.back.depthPass = StencilOp::Incr;
    drawTriangles(rast, fb, s, scene.clip());
    const uint8_t front = uint8_t(~7), back = 8;
    const bool ccwIsFront = frontFace == FrontFace::CounterClockwise;
    EXPECT_TRUE(stencilEquals(fb, scene.expected(ccwIsFront ? front : back, ccwIsFront ? back : front, 7)))
        << (ccwIsFront ? "CCW front" : "CW front");
    // Color only where the stencil test passed (the back-facing triangle).
    EXPECT_TRUE(samePlane(colorMaskPlane(fb), scene.expected(ccwIsFront ? 0 : 1, ccwIsFront ? 1 : 0, 0),
                          scene.kW, scene.kH));
  }
}

// gl_FrontFacing follows the same rule as the stencil face selection.
TEST(StencilFacing, FragmentShaderSeesFacing) {
  for (FrontFace frontFace : {FrontFace::CounterClockwise, FrontFace::Clockwise}) {
    Rasterizer rast;
    TwoFacings scene;
    Framebuffer fb = makeFramebuffer(scene.kW, scene.kH);
    clearAll(rast, fb);
    RenderState s;
    s.cull.frontFace = frontFace;
    Geometry g;
    g.clip = scene.clip();
    rast.draw(fb, makeDraw(s, std::move(g), [](const FragmentIn& in, FragmentOut& out) {
                out.color[0] = glm::vec4(in.frontFacing ? 1.0f : 2.0f);
                return true;
              }));
    rast.finish();
    std::vector<uint8_t> actual(scene.kW * scene.kH);
    for (size_t k = 0; k < actual.size(); ++k) actual[k] = uint8_t(fb.color(0)[k].r);
    const bool ccwIsFront = frontFace == FrontFace::CounterClockwise;
    EXPECT_TRUE(samePlane(actual, scene.expected(ccwIsFront ? 1 : 2, ccwIsFront ? 2 : 1, 0), scene.kW, scene.kH));
  }
}

// ---------------------------------------------------------------------------
// Disabled stencil test: neither tested nor modified.
// ---------------------------------------------------------------------------

TEST(StencilDisabled, BufferUntouchedAndFragmentsPass) {
  Rasterizer rast;
  Framebuffer fb = makeIndexedStencilFramebuffer(rast);
  RenderState s;
  s.stencil.enabled = false;
  for (StencilFace* face : {&s.stencil.front, &s.stencil.back}) {
    face->func = CompareFunc::Never;
    face->ref = 0x5A;
    face->stencilFail = StencilOp::Replace;
    face->depthFail = StencilOp::Invert;
    face->depthPass = StencilOp::Zero;
  }
  drawTriangles(rast, fb, s, fullScreenTriangle(true));
  drawTriangles(rast, fb, s, fullScreenTriangle(false));
  std::vector<uint8_t> expected(256);
  for (int k = 0; k < 256; ++k) expected[k] = uint8_t(k);
  EXPECT_TRUE(stencilEquals(fb, expected));
  EXPECT_TRUE(samePlane(colorMaskPlane(fb), std::vector<uint8_t>(256, 1), kSide, kSide));
}

// A framebuffer without a stencil plane behaves as if the test always
// passes (GL 4.5 §17.3.5: "If there is no stencil buffer, no stencil
// modification can occur, and it is as if the stencil test always passes").
TEST(StencilDisabled, NoStencilPlaneMeansTestPasses) {
  Rasterizer rast;
  FramebufferDesc desc;
  desc.width = desc.height = 8;
  desc.stencil = false;
  Framebuffer fb(desc);
  clearAll(rast, fb);
  StencilFace face;
  face.func = CompareFunc::Never;
  drawTriangles(rast, fb, stencilOnly(face), fullScreenTriangle());
  EXPECT_TRUE(samePlane(colorMaskPlane(fb), std::vector<uint8_t>(64, 1), 8, 8));
}

// ---------------------------------------------------------------------------
// Discarded fragments do not reach the stencil or depth update.
// ---------------------------------------------------------------------------

TEST(StencilDiscard, DiscardedFragmentsLeaveStencilAndDepth) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kSide, kSide);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f, 0);
  RenderState s = depthRecordingState();
  s.stencil.enabled = true;
  s.stencil.front.ref = s.stencil.back.ref = 9;
  s.stencil.front.depthPass = s.stencil.back.depthPass = StencilOp::Replace;
  Geometry g;
  g.clip = fullScreenTriangle(true, 0.0f);  // window depth 0.5
  DrawCall call = makeDraw(s, std::move(g), [](const FragmentIn& in, FragmentOut& out) {
    out.color[0] = glm::vec4(1.0f);
    return (in.x % 2) == 0;  // discard odd columns
  });
  call.shaderMayDiscard = true;
  rast.draw(fb, std::move(call));
  rast.finish();
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x) {
      const bool kept = x % 2 == 0;
      ASSERT_EQ(stencilAt(fb, x, y), kept ? 9 : 0) << x << "," << y;
      ASSERT_EQ(depthAt(fb, x, y), kept ? 0.5f : 1.0f) << x << "," << y;
      ASSERT_EQ(colorAt(fb, x, y).r, kept ? 1.0f : 0.0f) << x << "," << y;
    }
}

}  // namespace
}  // namespace sl::raster::test
