// Blending (GL 4.5 §17.3.8, Tables 17.1 and 17.2), the color write mask
// (§17.4.2), multiple color targets and clears honouring the write masks
// (§17.4.3).
//
// Color targets are float, so per GL no value is clamped at any stage of
// blending (clamping applies to fixed-point buffers only). Inputs are dyadic
// with few bits, so every expected value is exact (tolerances.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "raster_test_util.h"
#include "tolerances.h"

namespace sl::raster::test {
namespace {

const glm::vec4 kSrc(0.75f, 0.5f, 0.25f, 0.625f);
const glm::vec4 kDst(0.25f, 0.875f, 0.5f, 0.375f);
const glm::vec4 kConstant(0.125f, 0.5f, 0.75f, 0.25f);

// GL 4.5 Table 17.1: the factor for RGB (xyz) and for alpha (w).
glm::vec4 factor(BlendFactor f, glm::vec4 s, glm::vec4 d, glm::vec4 c) {
  const glm::vec4 one(1.0f);
  switch (f) {
    case BlendFactor::Zero: return glm::vec4(0.0f);
    case BlendFactor::One: return one;
    case BlendFactor::SrcColor: return s;
    case BlendFactor::OneMinusSrcColor: return one - s;
    case BlendFactor::DstColor: return d;
    case BlendFactor::OneMinusDstColor: return one - d;
    case BlendFactor::SrcAlpha: return glm::vec4(s.a);
    case BlendFactor::OneMinusSrcAlpha: return glm::vec4(1.0f - s.a);
    case BlendFactor::DstAlpha: return glm::vec4(d.a);
    case BlendFactor::OneMinusDstAlpha: return glm::vec4(1.0f - d.a);
    case BlendFactor::ConstantColor: return c;
    case BlendFactor::OneMinusConstantColor: return one - c;
    case BlendFactor::ConstantAlpha: return glm::vec4(c.a);
    case BlendFactor::OneMinusConstantAlpha: return glm::vec4(1.0f - c.a);
  }
  return glm::vec4(NAN);
}

// GL 4.5 Table 17.2 (MIN and MAX ignore the factors).
float equation(BlendEquation e, float s, float d, float sf, float df) {
  switch (e) {
    case BlendEquation::Add: return s * sf + d * df;
    case BlendEquation::Subtract: return s * sf - d * df;
    case BlendEquation::ReverseSubtract: return d * df - s * sf;
    case BlendEquation::Min: return std::min(s, d);
    case BlendEquation::Max: return std::max(s, d);
  }
  return NAN;
}

glm::vec4 blendReference(const BlendState& b, glm::vec4 s, glm::vec4 d) {
  if (!b.enabled) return s;
  const glm::vec4 srgb = factor(b.srcRgb, s, d, b.constantColor), drgb = factor(b.dstRgb, s, d, b.constantColor);
  const glm::vec4 sa = factor(b.srcAlpha, s, d, b.constantColor), da = factor(b.dstAlpha, s, d, b.constantColor);
  glm::vec4 r;
  for (int i = 0; i < 3; ++i) r[i] = equation(b.rgbEquation, s[i], d[i], srgb[i], drgb[i]);
  r.a = equation(b.alphaEquation, s.a, d.a, sa.a, da.a);
  return r;
}

// Clears to dst, draws a full-screen triangle of color src, returns a pixel.
glm::vec4 blendOnGpu(const BlendState& blend, glm::vec4 src, glm::vec4 dst, ColorMask mask = {}) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(4, 4);
  clearAll(rast, fb, dst);
  RenderState s;
  s.blend = blend;
  s.colorMask = mask;
  drawTriangles(rast, fb, s, fullScreenTriangle(), src);
  for (size_t k = 1; k < fb.color(0).size(); ++k) EXPECT_EQ(fb.color(0)[k], fb.color(0)[0]) << "not uniform";
  return colorAt(fb, 2, 1);
}

void expectColorNear(glm::vec4 actual, glm::vec4 expected, const std::string& what) {
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(actual[i], expected[i], tol::kBlendAbsolute) << what << " channel " << i;
}

// ---------------------------------------------------------------------------
// The two named presets.
// ---------------------------------------------------------------------------

TEST(BlendPreset, AlphaIsSourceOver) {
  const BlendState b = BlendState::alpha();
  EXPECT_TRUE(b.enabled);
  EXPECT_EQ(b.rgbEquation, BlendEquation::Add);
  EXPECT_EQ(b.srcRgb, BlendFactor::SrcAlpha);
  EXPECT_EQ(b.dstRgb, BlendFactor::OneMinusSrcAlpha);
  const glm::vec4 out = blendOnGpu(b, kSrc, kDst);
  // RGB: src * a + dst * (1 - a), a = 0.625.
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(out[i], kSrc[i] * 0.625f + kDst[i] * 0.375f, tol::kBlendAbsolute) << "channel " << i;
  // Alpha by whatever alpha factors the preset declares.
  EXPECT_NEAR(out.a, blendReference(b, kSrc, kDst).a, tol::kBlendAbsolute);
}

TEST(BlendPreset, AdditiveSumsEveryChannel) {
  const BlendState b = BlendState::additive();
  EXPECT_TRUE(b.enabled);
  expectColorNear(blendOnGpu(b, kSrc * 0.5f, kDst * 0.5f), (kSrc + kDst) * 0.5f, "additive");
}

TEST(BlendPreset, AlphaAppliedTwiceComposesInOrder) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(4, 4);
  clearAll(rast, fb, kDst);
  RenderState s;
  s.blend = BlendState::alpha();
  const glm::vec4 first(1.0f, 0.0f, 0.5f, 0.5f), second(0.0f, 1.0f, 0.25f, 0.25f);
  submitTriangles(rast, fb, s, fullScreenTriangle(), first);
  submitTriangles(rast, fb, s, fullScreenTriangle(), second);
  rast.finish();
  const glm::vec4 expected = blendReference(s.blend, second, blendReference(s.blend, first, kDst));
  expectColorNear(colorAt(fb, 3, 3), expected, "second over first over clear");
}

// ---------------------------------------------------------------------------
// Every factor pair (ADD) and every equation.
// ---------------------------------------------------------------------------

constexpr std::array<BlendFactor, 14> kFactors = {
    BlendFactor::Zero, BlendFactor::One, BlendFactor::SrcColor, BlendFactor::OneMinusSrcColor,
    BlendFactor::DstColor, BlendFactor::OneMinusDstColor, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha,
    BlendFactor::DstAlpha, BlendFactor::OneMinusDstAlpha, BlendFactor::ConstantColor,
    BlendFactor::OneMinusConstantColor, BlendFactor::ConstantAlpha, BlendFactor::OneMinusConstantAlpha};

TEST(BlendFactors, EverySourceAndDestinationFactor) {
  for (BlendFactor sf : kFactors)
    for (BlendFactor df : kFactors) {
      BlendState b;
      b.enabled = true;
      b.srcRgb = sf;
      b.dstRgb = df;
      // Alpha uses a different pair so that RGB/alpha mix-ups show.
      b.srcAlpha = df;
      b.dstAlpha = sf;
      b.constantColor = kConstant;
      expectColorNear(blendOnGpu(b, kSrc, kDst), blendReference(b, kSrc, kDst),
                      "src " + std::to_string(int(sf)) + " dst " + std::to_string(int(df)));
    }
}

TEST(BlendEquations, EveryEquationSeparateForRgbAndAlpha) {
  const BlendEquation eqs[] = {BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract,
                               BlendEquation::Min, BlendEquation::Max};
  for (BlendEquation rgb : eqs)
    for (BlendEquation alpha : eqs) {
      BlendState b;
      b.enabled = true;
      b.rgbEquation = rgb;
      b.alphaEquation = alpha;
      // Factors per equation so that every result stays in [0, 1] (negative
      // results are checked separately below): SUBTRACT src * 1 - dst / 4,
      // REVERSE_SUBTRACT dst * 1 - src / 4, otherwise src * a + dst / 4.
      auto factorsFor = [](BlendEquation e) {
        if (e == BlendEquation::Subtract) return std::pair{BlendFactor::One, BlendFactor::ConstantAlpha};
        if (e == BlendEquation::ReverseSubtract) return std::pair{BlendFactor::ConstantAlpha, BlendFactor::One};
        return std::pair{BlendFactor::SrcAlpha, BlendFactor::ConstantAlpha};
      };
      std::tie(b.srcRgb, b.dstRgb) = factorsFor(rgb);
      std::tie(b.srcAlpha, b.dstAlpha) = factorsFor(alpha);
      b.constantColor = kConstant;  // alpha 0.25
      const glm::vec4 expected = blendReference(b, kSrc, kDst);
      expectColorNear(blendOnGpu(b, kSrc, kDst), expected,
                      "rgb eq " + std::to_string(int(rgb)) + " alpha eq " + std::to_string(int(alpha)));
    }
}

// A float target keeps values outside [0, 1] (no clamping for float buffers,
// GL 4.5 §17.3.8).
TEST(BlendEquations, FloatTargetIsNotClamped) {
  BlendState b;
  b.enabled = true;
  b.dstRgb = b.dstAlpha = BlendFactor::One;
  b.rgbEquation = b.alphaEquation = BlendEquation::Subtract;  // src - dst
  expectColorNear(blendOnGpu(b, kDst, kSrc), kDst - kSrc, "negative results");
  b.rgbEquation = b.alphaEquation = BlendEquation::Add;  // src + dst
  expectColorNear(blendOnGpu(b, glm::vec4(0.75f), glm::vec4(0.5f)), glm::vec4(1.25f), "results above one");
}

TEST(BlendDisabled, SourceReplacesDestination) {
  expectColorNear(blendOnGpu(BlendState{}, kSrc, kDst), kSrc, "disabled");
}

// ---------------------------------------------------------------------------
// Color mask and multiple targets.
// ---------------------------------------------------------------------------

TEST(ColorWriteMask, OnlyMaskedChannelsChange) {
  const ColorMask masks[] = {{true, false, true, false}, {false, true, false, true}, {false, false, false, false},
                             {true, true, true, true}};
  for (const ColorMask m : masks) {
    for (const BlendState& b : {BlendState{}, BlendState::alpha()}) {
      const glm::vec4 blended = blendReference(b, kSrc, kDst);
      const bool on[4] = {m.r, m.g, m.b, m.a};
      glm::vec4 expected;
      for (int i = 0; i < 4; ++i) expected[i] = on[i] ? blended[i] : kDst[i];
      expectColorNear(blendOnGpu(b, kSrc, kDst, m), expected,
                      std::string("mask ") + (m.r ? "r" : "-") + (m.g ? "g" : "-") + (m.b ? "b" : "-") + (m.a ? "a" : "-"));
    }
  }
}

TEST(ColorTargets, EveryTargetWrittenAndBlended) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(4, 4, 3);
  clearAll(rast, fb, kDst);
  RenderState s;
  s.blend = BlendState::additive();
  Geometry g;
  g.clip = fullScreenTriangle();
  rast.draw(fb, makeDraw(s, std::move(g), [](const FragmentIn&, FragmentOut& out) {
              out.color[0] = glm::vec4(0.5f);
              out.color[1] = glm::vec4(0.25f, 0.0f, 0.125f, 0.0f);
              out.color[2] = glm::vec4(0.0f, 0.0625f, 0.0f, 0.5f);
              return true;
            }));
  rast.finish();
  expectColorNear(colorAt(fb, 1, 1, 0), kDst + glm::vec4(0.5f), "target 0");
  expectColorNear(colorAt(fb, 1, 1, 1), kDst + glm::vec4(0.25f, 0.0f, 0.125f, 0.0f), "target 1");
  expectColorNear(colorAt(fb, 1, 1, 2), kDst + glm::vec4(0.0f, 0.0625f, 0.0f, 0.5f), "target 2");
}

TEST(ColorTargets, NoFragmentShaderWritesNoColor) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(4, 4);
  clearAll(rast, fb, kDst, 1.0f);
  Geometry g;
  g.clip = fullScreenTriangle(true, 0.0f);
  rast.draw(fb, makeDraw(depthRecordingState(), std::move(g), {}));
  rast.finish();
  expectColorNear(colorAt(fb, 1, 1), kDst, "color untouched");
  EXPECT_EQ(depthAt(fb, 1, 1), 0.5f) << "depth still written";
}

// ---------------------------------------------------------------------------
// Clears (GL 4.5 §17.4.3): color mask, stencil write mask and depth mask
// apply; the depth clear value is clamped to [0, 1].
// ---------------------------------------------------------------------------

Framebuffer prefilled(Rasterizer& rast) {
  Framebuffer fb = makeFramebuffer(8, 4, 2);
  clearAll(rast, fb, kDst, 0.625f, 0xA5);
  return fb;
}

TEST(Clear, ColorMaskPerChannel) {
  Rasterizer rast;
  Framebuffer fb = prefilled(rast);
  ClearValues v;
  v.clearDepth = v.clearStencil = false;
  v.color = kSrc;
  v.colorMask[0] = true, v.colorMask[1] = false, v.colorMask[2] = true, v.colorMask[3] = false;
  rast.clear(fb, v);
  for (int t = 0; t < 2; ++t)
    for (const glm::vec4& c : fb.color(t)) EXPECT_EQ(c, glm::vec4(kSrc.r, kDst.g, kSrc.b, kDst.a)) << "target " << t;
  for (float d : fb.depth()) EXPECT_EQ(d, 0.625f);
  for (uint8_t s : fb.stencil()) EXPECT_EQ(s, 0xA5);
}

TEST(Clear, StencilWriteMask) {
  Rasterizer rast;
  Framebuffer fb = prefilled(rast);
  ClearValues v;
  v.clearColor = v.clearDepth = false;
  v.stencil = 0x3C;
  v.stencilWriteMask = 0x0F;
  rast.clear(fb, v);
  for (uint8_t s : fb.stencil()) EXPECT_EQ(s, (0xA5 & 0xF0) | (0x3C & 0x0F));
  for (const glm::vec4& c : fb.color(0)) EXPECT_EQ(c, kDst);
}

TEST(Clear, DepthWriteMaskOffKeepsDepth) {
  Rasterizer rast;
  Framebuffer fb = prefilled(rast);
  ClearValues v;
  v.depth = 0.25f;
  v.depthWriteMask = false;
  rast.clear(fb, v);
  for (float d : fb.depth()) EXPECT_EQ(d, 0.625f);
  for (uint8_t s : fb.stencil()) EXPECT_EQ(s, 0);
}

TEST(Clear, DepthValueClampedToUnitRange) {
  Rasterizer rast;
  Framebuffer fb = prefilled(rast);
  ClearValues v;
  v.depth = 2.0f;
  rast.clear(fb, v);
  for (float d : fb.depth()) EXPECT_EQ(d, 1.0f);
  v.depth = -0.5f;
  rast.clear(fb, v);
  for (float d : fb.depth()) EXPECT_EQ(d, 0.0f);
}

TEST(Clear, FinishesQueuedDrawsFirst) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(8, 8);
  clearAll(rast, fb);
  RenderState s = countingState();
  submitTriangles(rast, fb, s, fullScreenTriangle());
  ClearValues v;
  v.clearStencil = false;
  v.color = glm::vec4(0.5f);
  rast.clear(fb, v);  // the queued draw runs before the clear
  for (uint8_t st : fb.stencil()) EXPECT_EQ(st, 1);
  for (const glm::vec4& c : fb.color(0)) EXPECT_EQ(c, glm::vec4(0.5f));
}

// Rasterizer::queueClear: each tile is cleared before the draws queued after
// the clear, the tiles they miss included, with the same bytes as clear()
// and then the draws. The draws take the rasterizer's several paths: a
// fragment shader, depth only, a wrapping stencil count and a run shader.
TEST(Clear, QueuedClearGivesTheBytesOfClearThenDraws) {
  const std::vector<glm::vec4> slanted = {{-1, -1, -1, 1}, {1.5f, -1, 0.5f, 1}, {-1, 1.2f, 0.2f, 1}};
  const std::vector<glm::vec4> facing = {{-0.2f, -0.8f, -0.6f, 1}, {0.9f, 0.9f, 0.6f, 1}, {0.9f, -0.8f, 0.0f, 1}};
  auto render = [&](int threads, int tileSize, bool queued) {
    Rasterizer rast(RasterConfig{threads, tileSize});
    Framebuffer fb = makeFramebuffer(40, 24, 2);
    clearAll(rast, fb, kDst, 0.625f, 0xA5);
    ClearValues v;
    v.color = kSrc;
    v.colorMask[1] = false;
    v.depth = 0.25f;
    v.stencil = 0x3C;
    v.stencilWriteMask = 0x0F;
    if (queued) {
      rast.queueClear(fb, v);
    } else {
      rast.clear(fb, v);
    }
    RenderState shaded = countingState();
    shaded.depth.testEnabled = true;
    shaded.stencil.front.depthFail = shaded.stencil.back.depthFail = StencilOp::DecrWrap;
    submitTriangles(rast, fb, shaded, slanted, glm::vec4(0.5f));
    RenderState depthOnly = depthRecordingState();
    depthOnly.depth.func = CompareFunc::Less;
    depthOnly.colorMask = {false, false, false, false};
    Geometry g;
    g.clip = facing;
    rast.draw(fb, makeDraw(depthOnly, std::move(g), {}));
    RenderState counting = countingState();
    counting.depth.testEnabled = true;
    counting.depth.writeMask = false;
    counting.stencil.front.depthPass = counting.stencil.back.depthPass = StencilOp::Keep;
    counting.stencil.front.depthFail = counting.stencil.back.depthFail = StencilOp::IncrWrap;
    counting.colorMask = {false, false, false, false};
    Geometry h;
    h.clip = slanted;
    rast.draw(fb, makeDraw(counting, std::move(h), {}));
    RenderState visible;
    visible.depth.testEnabled = true;
    visible.depth.func = CompareFunc::LessEqual;
    Geometry r;
    r.clip = fullScreenTriangle(true, -0.4f);
    DrawCall run = makeDraw(visible, std::move(r), {});
    run.runShader = [](const FragmentRun& in, FragmentRunOut& out) {
      for (int i = 0; i < in.count; ++i) out.color[0][i] = glm::vec4(float(in.x[i]), float(in.y[i]), 0.0f, 1.0f);
    };
    rast.draw(fb, std::move(run));
    rast.finish();
    return fb;
  };
  const Framebuffer expected = render(1, 8, false);
  for (const int threads : {1, 3}) {
    for (const int tileSize : {8, 16, 64}) {
      const Framebuffer fb = render(threads, tileSize, true);
      const std::string where = std::to_string(threads) + " threads, tile " + std::to_string(tileSize);
      EXPECT_EQ(fb.depth(), expected.depth()) << where;
      EXPECT_EQ(fb.stencil(), expected.stencil()) << where;
      for (int t = 0; t < 2; ++t) EXPECT_EQ(fb.color(t), expected.color(t)) << where << ", target " << t;
    }
  }
  // The draws saw the cleared values: their stencil steps from the masked
  // clear's 0xAC where they reached the pixel, and both values are present.
  const auto& stencil = expected.stencil();
  EXPECT_NE(std::count(stencil.begin(), stencil.end(), uint8_t(0xAC)), 0);
  EXPECT_NE(std::count(stencil.begin(), stencil.end(), uint8_t(0xAC)), std::ptrdiff_t(stencil.size()));
}

// A queued clear alone is done by finish(), or by a draw into another
// framebuffer, which finishes what is queued first.
TEST(Clear, QueuedClearIsDoneByFinishOrAnotherTarget) {
  Rasterizer rast(RasterConfig{2, 8});
  Framebuffer fb = prefilled(rast);
  Framebuffer other = makeFramebuffer(8, 8);
  ClearValues v;
  v.color = kSrc;
  v.depth = 0.25f;
  v.stencil = 0x3C;
  rast.queueClear(fb, v);
  rast.finish();
  for (const glm::vec4& c : fb.color(1)) EXPECT_EQ(c, kSrc);
  for (float d : fb.depth()) EXPECT_EQ(d, 0.25f);
  for (uint8_t s : fb.stencil()) EXPECT_EQ(s, 0x3C);
  v.depth = 0.75f;
  rast.queueClear(fb, v);
  drawTriangles(rast, other, countingState(), fullScreenTriangle());
  for (float d : fb.depth()) EXPECT_EQ(d, 0.75f);
  for (uint8_t s : other.stencil()) EXPECT_EQ(s, 1);
}

}  // namespace
}  // namespace sl::raster::test
