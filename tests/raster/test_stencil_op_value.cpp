// The stencil operation value (StencilFace::opValue), this project's
// extension of GL 4.5's stencil stage modeled on AMD_stencil_operation_extended:
// INCR, DECR and their wrapping forms step by the value instead of 1. The
// shadow-volume technique uses it to add an edge's multiplicity k in one
// fragment instead of k.
#include <gtest/gtest.h>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kSide = 16;  // 256 pixels: the stencil holds each stored value once

// One full-screen draw with `op` on depth pass, stepping by k, over a stencil
// holding 0..255.
std::vector<uint8_t> afterOneDraw(StencilOp op, uint8_t k) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kSide, kSide, 0);
  clearAll(rast, fb);
  for (size_t i = 0; i < fb.stencil().size(); ++i) fb.stencil()[i] = uint8_t(i);
  RenderState state;
  state.stencil.enabled = true;
  state.stencil.front.depthPass = state.stencil.back.depthPass = op;
  state.stencil.front.opValue = state.stencil.back.opValue = k;
  submitTriangles(rast, fb, state, fullScreenTriangle());
  rast.finish();
  return fb.stencil();
}

TEST(StencilOpValue, StepsByTheValueSaturatingOrWrapping) {
  for (const int k : {1, 2, 3, 200, 255}) {
    SCOPED_TRACE(testing::Message() << "k " << k);
    const std::vector<uint8_t> incr = afterOneDraw(StencilOp::Incr, uint8_t(k)),
                               incrWrap = afterOneDraw(StencilOp::IncrWrap, uint8_t(k)),
                               decr = afterOneDraw(StencilOp::Decr, uint8_t(k)),
                               decrWrap = afterOneDraw(StencilOp::DecrWrap, uint8_t(k));
    for (int stored = 0; stored < 256; ++stored) {
      EXPECT_EQ(incr[size_t(stored)], std::min(stored + k, 255)) << stored;
      EXPECT_EQ(incrWrap[size_t(stored)], (stored + k) % 256) << stored;
      EXPECT_EQ(decr[size_t(stored)], std::max(stored - k, 0)) << stored;
      EXPECT_EQ(decrWrap[size_t(stored)], (stored - k + 256) % 256) << stored;
    }
  }
}

// The default is GL's step of one; other ops ignore the value.
TEST(StencilOpValue, DefaultIsOneAndOtherOpsIgnoreIt) {
  EXPECT_EQ(StencilFace{}.opValue, 1);
  for (const StencilOp op : {StencilOp::Keep, StencilOp::Zero, StencilOp::Replace, StencilOp::Invert}) {
    EXPECT_EQ(afterOneDraw(op, 7), afterOneDraw(op, 1));
  }
}

}  // namespace
}  // namespace sl::raster::test
