// The classification on constructed cases, every expected figure counted by
// hand from the masks (report_test_util.h: a 16 x 8 floor lit from above).
#include <gtest/gtest.h>

#include <algorithm>

#include "pipeline/report/classify.h"
#include "report_test_util.h"

namespace sl::report {
namespace {

using test::downLight;
using test::makeFrame;
using test::makeTruth;

constexpr int kW = 16, kH = 8;
const auto kLeftHalf = [](int x, int) { return x < 8; };  // the true shadow: columns 0..7
const auto kEverything = [](int, int) { return true; };
const auto kNothing = [](int, int) { return false; };

TEST(Classify, PerfectTechniqueHasNoFalsePixel) {
  const Classification c =
      classify(makeFrame(kW, kH, kLeftHalf), makeTruth(kW, kH, kLeftHalf), downLight(), ClassifyOptions{});
  EXPECT_EQ(c.counts.counted, kW * kH);
  EXPECT_EQ(c.counts.correctLit, 64);
  EXPECT_EQ(c.counts.correctShadowed, 64);
  EXPECT_EQ(c.counts.falseTotal(), 0);
  EXPECT_EQ(c.visibilityMae, 0.0);
}

TEST(Classify, ShadowEverything) {
  // Truth lit in columns 8..15 (64 pixels), all facing the light: acne.
  // The true boundary lies between columns 7 and 8, so columns 7 and 8 are
  // boundary pixels; within 2 pixels of one: columns 5..10; of the false
  // pixels (8..15) columns 8, 9, 10 are aliasing: 3 x 8 = 24.
  const Classification c =
      classify(makeFrame(kW, kH, kEverything), makeTruth(kW, kH, kLeftHalf), downLight(), ClassifyOptions{});
  EXPECT_EQ(c.counts.correctShadowed, 64);
  EXPECT_EQ(c.counts.correctLit, 0);
  EXPECT_EQ(c.counts.falseShadowAcne, 64);
  EXPECT_EQ(c.counts.falseShadowOther, 0);
  EXPECT_EQ(c.counts.falseLight(), 0);
  EXPECT_EQ(c.counts.falseShadowAliasing, 24);
  EXPECT_EQ(c.counts.bias(), 40);
  EXPECT_DOUBLE_EQ(c.counts.falsePercent(), 50.0);
  EXPECT_DOUBLE_EQ(c.visibilityMae, 0.5);
  EXPECT_DOUBLE_EQ(c.visibilityRms, std::sqrt(0.5));
  EXPECT_EQ(c.pixelClass[0], PixelClass::CorrectShadowed);
  EXPECT_EQ(c.pixelClass[15], PixelClass::FalseShadowAcne);
}

TEST(Classify, SurfacesFacingAwayFromTheLightAreNotJudged) {
  Frame frame = makeFrame(kW, kH, kEverything);
  for (glm::vec4& n : frame.normal) n = glm::vec4(0.0f, -1.0f, 0.0f, 1.0f);  // n . l < 0
  const Classification c = classify(frame, makeTruth(kW, kH, kLeftHalf), downLight(), ClassifyOptions{});
  EXPECT_EQ(c.counts.facingAway, kW * kH);
  EXPECT_EQ(c.counts.counted, 0);
  EXPECT_EQ(c.counts.falseTotal(), 0);
  EXPECT_EQ(c.pixelClass[0], PixelClass::FacingAway);
}

TEST(Classify, ReportedCastersSplitAcneFromOtherFalseShadow) {
  // Shadow everything; the technique says columns 8..11 were shadowed by the
  // floor itself (mesh 0) and columns 12..15 by another mesh (7): 32 acne,
  // 32 other among the 64 false shadows.
  Frame frame = makeFrame(kW, kH, kEverything);
  frame.shadowCaster.assign(size_t(kW) * kH, -1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const size_t p = size_t(y) * kW + size_t(x);
      frame.shadowCaster[p] = x < 12 ? frame.meshId[p] : 7;
    }
  const Classification c = classify(frame, makeTruth(kW, kH, kLeftHalf), downLight(), ClassifyOptions{});
  EXPECT_EQ(c.counts.falseShadowAcne, 32);
  EXPECT_EQ(c.counts.falseShadowOther, 32);
}

TEST(Classify, ShadowNothing) {
  // Truth shadowed in columns 0..7; the occluder touches the floor (0.01
  // away) in columns 0..3 and is 1 away in 4..7. Contact distance 0.1:
  // 32 contact, 32 other. Aliasing: columns 5, 6, 7 = 24.
  ClassifyOptions options;
  options.contactDistance = 0.1f;
  const auto distance = [](int x, int) { return x < 4 ? 0.01f : 1.0f; };
  const Classification c =
      classify(makeFrame(kW, kH, kNothing), makeTruth(kW, kH, kLeftHalf, distance), downLight(), options);
  EXPECT_EQ(c.counts.correctLit, 64);
  EXPECT_EQ(c.counts.falseShadow(), 0);
  EXPECT_EQ(c.counts.falseLightContact, 32);
  EXPECT_EQ(c.counts.falseLightOther, 32);
  EXPECT_EQ(c.counts.falseLightAliasing, 24);
  EXPECT_EQ(c.counts.aliasing(), 24);
}

TEST(Classify, TruthShiftedByKPixels) {
  // The technique's shadow is columns 0..7, the truth's is shifted left by
  // k = 3: columns 0..4. False shadow: columns 5..7, 24 pixels, all acne.
  // Boundary pixels: columns 4 and 5.
  const int k = 3;
  const auto shifted = [k](int x, int) { return x < 8 - k; };
  const Frame frame = makeFrame(kW, kH, kLeftHalf);
  const truth::TruthFrame truth = makeTruth(kW, kH, shifted);
  for (const int radius : {0, 1, 2, 5}) {
    ClassifyOptions options;
    options.aliasingRadius = radius;
    const Classification c = classify(frame, truth, downLight(), options);
    EXPECT_EQ(c.counts.falseShadowAcne, 24);
    EXPECT_EQ(c.counts.falseLight(), 0);
    EXPECT_EQ(c.counts.correctShadowed, 5 * kH);
    EXPECT_EQ(c.counts.correctLit, 8 * kH);
    // Within `radius` of column 4 or 5, among false columns 5..7: 5..min(7, 5 + radius).
    const int aliasingColumns = std::min(7, 5 + radius) - 5 + 1;
    EXPECT_EQ(c.counts.falseShadowAliasing, aliasingColumns * kH) << "radius " << radius;
  }
}

TEST(Classify, ShiftedVerticallyAndBothWays) {
  // Technique: rows 0..3 shadowed; truth: rows 0..4. Row 4 is false light
  // (16 pixels), at the boundary (rows 4 | 5): all aliasing at radius 0.
  const Frame frame = makeFrame(kW, kH, [](int, int y) { return y < 4; });
  const truth::TruthFrame truth = makeTruth(kW, kH, [](int, int y) { return y < 5; });
  ClassifyOptions options;
  options.aliasingRadius = 0;
  const Classification c = classify(frame, truth, downLight(), options);
  EXPECT_EQ(c.counts.falseLightOther, 16);
  EXPECT_EQ(c.counts.falseLightAliasing, 16);
  EXPECT_EQ(c.counts.falseShadow(), 0);
}

TEST(Classify, BackgroundAndPrimaryMismatchAreNotJudged) {
  Frame frame = makeFrame(kW, kH, kEverything);
  truth::TruthFrame truth = makeTruth(kW, kH, kLeftHalf);
  for (int x = 0; x < kW; ++x) frame.position[size_t(x)].w = 0.0f;  // row 0: background
  truth.primaryMismatch[size_t(kW) + 15] = 1;                         // (15, 1): excluded
  truth.primaryMismatch[size_t(kW) + 0] = 1;                          // (0, 1): excluded
  const Classification c = classify(frame, truth, downLight(), ClassifyOptions{});
  EXPECT_EQ(c.counts.background, kW);
  EXPECT_EQ(c.counts.excluded, 2);
  EXPECT_EQ(c.counts.counted, kW * kH - kW - 2);
  EXPECT_EQ(c.counts.falseShadowAcne, 8 * (kH - 1) - 1);
  EXPECT_EQ(c.pixelClass[size_t(kW) + 15], PixelClass::Excluded);
  EXPECT_EQ(c.pixelClass[0], PixelClass::Background);
}

TEST(Classify, SoftVisibilityErrors) {
  // Technique 0.75 everywhere against a lit truth: MAE = RMS = 0.25, and
  // 0.75 counts as lit, so no false pixel.
  Frame frame = makeFrame(kW, kH, kNothing);
  for (float& v : frame.visibility) v = 0.75f;
  const Classification c = classify(frame, makeTruth(kW, kH, kNothing), downLight(), ClassifyOptions{});
  EXPECT_DOUBLE_EQ(c.visibilityMae, 0.25);
  EXPECT_DOUBLE_EQ(c.visibilityRms, 0.25);
  EXPECT_EQ(c.counts.falseTotal(), 0);
}

TEST(Classify, StencilCountHistogram) {
  // Shadowed pixels cross one light-facing and one away-facing triangle.
  Frame frame = makeFrame(kW, kH, kLeftHalf);
  const truth::TruthFrame truth = makeTruth(kW, kH, kLeftHalf);
  for (size_t p = 0; p < frame.stencil.size(); ++p) frame.stencil[p] = truth.crossingsLightFacing[p] ? 1 : 0;
  frame.stencil[0] = 3;     // +2 against the closed-volume count 1
  frame.stencil[15] = 255;  // -1 modulo 256 against 0
  ClassifyOptions options;
  options.expectedStencil = expectedClosedVolumes;
  Classification c = classify(frame, truth, downLight(), options);
  EXPECT_TRUE(c.stencilChecked);
  EXPECT_EQ(c.stencilCountErrors, 2);
  EXPECT_EQ(c.stencilErrorHistogram.at(0), kW * kH - 2);
  EXPECT_EQ(c.stencilErrorHistogram.at(2), 1);
  EXPECT_EQ(c.stencilErrorHistogram.at(-1), 1);
  // One volume per triangle expects 2 in the shadow: 63 shadowed pixels read -1.
  options.expectedStencil = expectedStencilByName("triangles");
  c = classify(frame, truth, downLight(), options);
  EXPECT_EQ(c.stencilErrorHistogram.at(-1), 63 + 1);
  EXPECT_EQ(c.stencilErrorHistogram.at(1), 1);
  // Signed volumes expect 0 everywhere: the shadow reads +1.
  options.expectedStencil = expectedStencilByName("signed");
  c = classify(frame, truth, downLight(), options);
  EXPECT_EQ(c.stencilErrorHistogram.at(1), 63);
  EXPECT_FALSE(expectedStencilByName("nope"));
}

// A count error within the aliasing radius (2 pixels) of a change of the
// true count (the shadow's edge between columns 7 and 8, or a pixel without
// surface) is at a count edge; one inside a region of equal counts is not.
TEST(Classify, StencilCountErrorsAtCountEdges) {
  Frame frame = makeFrame(kW, kH, kLeftHalf);
  const truth::TruthFrame truth = makeTruth(kW, kH, kLeftHalf);
  for (size_t p = 0; p < frame.stencil.size(); ++p) frame.stencil[p] = truth.crossingsLightFacing[p] ? 1 : 0;
  const size_t inside = 3 * kW + 4, besideTheEdge = 3 * kW + 9, besideAHole = 6 * kW + 12;
  frame.stencil[inside] = 2;
  frame.stencil[besideTheEdge] = 1;
  frame.stencil[besideAHole] = 4;
  frame.position[5 * kW + 13].w = 0.0f;  // no surface at (13, 5)
  std::fill(frame.primitiveId.begin(), frame.primitiveId.end(), 0);  // one triangle, but...
  frame.primitiveId[1 * kW + 14] = 1;                               // ...at (14, 1)
  frame.stencil[0 * kW + 13] = 3;  // next to another triangle: at an edge
  ClassifyOptions options;
  options.expectedStencil = expectedClosedVolumes;
  const Classification c = classify(frame, truth, downLight(), options);
  EXPECT_EQ(c.stencilCountErrors, 4);
  EXPECT_EQ(c.stencilCountErrorsAtEdges, 3);
  ASSERT_EQ(c.stencilErrors.size(), 4u);
  EXPECT_EQ(c.stencilErrors[0], (StencilError{13, 3, 0, true}));
  EXPECT_EQ(c.stencilErrors[1], (StencilError{inside, 2, 1, false}));
  EXPECT_EQ(c.stencilErrors[2], (StencilError{besideTheEdge, 1, 0, true}));
  EXPECT_EQ(c.stencilErrors[3], (StencilError{besideAHole, 4, 0, true}));
  const std::vector<uint8_t> edges = countEdges(frame, truth, expectedClosedVolumes, 2);
  for (int y = 0; y < 3; ++y) {  // rows 3 to 7 lie near the hole too
    for (int x = 0; x < 12; ++x) EXPECT_EQ(edges[size_t(y * kW + x)], x >= 6 && x <= 9 ? 1 : 0) << x << "," << y;
  }
  for (int y = 0; y < 3; ++y) {  // around the other triangle at (14, 1), within one pixel
    for (int x = 12; x < kW; ++x) EXPECT_EQ(edges[size_t(y * kW + x)], x >= 13 ? 1 : 0) << x << "," << y;
  }
  EXPECT_EQ(edges[5 * kW + 13], 0) << "no surface: not judged";
  EXPECT_EQ(countEdges(frame, truth, expectedClosedVolumes, 1)[3 * kW + 9], 0) << "two columns from the edge";
}

// Counts that a nonzero multiple of 256 leaves at 0 in an 8-bit stencil:
// the stencil reads 0 there and is right modulo 256, so the histogram cannot
// show them; they are counted apart.
TEST(Classify, StencilCountsThatWrapToZeroAreCountedApart) {
  Frame frame = makeFrame(kW, kH, kNothing);  // every stencil 0, every pixel lit
  truth::TruthFrame truth = makeTruth(kW, kH, kNothing);
  // By hand: 256 light-facing crossings at 3 pixels, 512 at one, 255 and
  // 257 (not multiples) at two more, 0 everywhere else.
  for (const size_t p : {size_t(5), size_t(17), size_t(40)}) truth.crossingsLightFacing[p] = 256;
  truth.crossingsLightFacing[63] = 512;
  truth.crossingsLightFacing[1] = 255;
  truth.crossingsLightFacing[2] = 257;
  for (const size_t p : {size_t(1), size_t(2), size_t(5), size_t(17), size_t(40), size_t(63)})
    truth.visibility[p] = 0.0f;
  ClassifyOptions options;
  options.expectedStencil = expectedClosedVolumes;
  const Classification c = classify(frame, truth, downLight(), options);
  EXPECT_EQ(c.stencilWrappedToZero, 4);
  EXPECT_EQ(c.stencilWrappedToZeroPixels, (std::vector<size_t>{5, 17, 40, 63}));
  // 255 and 257 read as -1 and +1 modulo 256 against the stencil's 0; the
  // four wrapped pixels agree with it (difference 0).
  EXPECT_EQ(c.stencilCountErrors, 2);
  EXPECT_EQ(c.stencilErrorHistogram.at(0), kW * kH - 2);
  // The lit stencil there is false light: the 8-bit limit, counted as usual.
  EXPECT_EQ(c.counts.falseLight(), 6);
  // Signed volumes: 256 light-facing minus 512 away-facing is -256, a
  // nonzero multiple too; without a stencil check nothing is counted.
  truth.crossingsAwayFacing[5] = 512;
  options.expectedStencil = expectedSignedVolumes;
  EXPECT_EQ(classify(frame, truth, downLight(), options).stencilWrappedToZeroPixels,
            (std::vector<size_t>{5, 17, 40, 63}));
  options.expectedStencil = {};
  EXPECT_EQ(classify(frame, truth, downLight(), options).stencilWrappedToZero, 0);
}

TEST(Classify, Deterministic) {
  const Frame frame = makeFrame(kW, kH, [](int x, int y) { return (x * 7 + y * 3) % 5 < 2; });
  const truth::TruthFrame truth = makeTruth(kW, kH, [](int x, int y) { return (x + y) % 4 == 0; });
  const Classification a = classify(frame, truth, downLight(), ClassifyOptions{});
  const Classification b = classify(frame, truth, downLight(), ClassifyOptions{});
  EXPECT_EQ(a.counts, b.counts);
  EXPECT_EQ(a.pixelClass, b.pixelClass);
  EXPECT_EQ(a.nearBoundary, b.nearBoundary);
}

TEST(Classify, RefusesMismatchedInputs) {
  const Frame frame = makeFrame(kW, kH, kNothing);
  EXPECT_THROW(classify(frame, makeTruth(kW + 1, kH, kNothing), downLight(), {}), std::invalid_argument);
  ClassifyOptions options;
  options.light = 1;
  EXPECT_THROW(classify(frame, makeTruth(kW, kH, kNothing), downLight(), options), std::invalid_argument);
}

}  // namespace
}  // namespace sl::report
