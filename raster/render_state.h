// The per-draw render state, modeled field by field on OpenGL 4.5 state.
//
// A draw takes its RenderState by value; nothing in the rasterizer reads any
// other state. Every field's default is GL's initial value (GL 4.5 Tables
// 23.x), so a default-constructed RenderState behaves like a fresh context:
// depth test off, stencil test off, no culling, no blending, all writes on.
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec4.hpp>

#include "raster/conventions.h"

namespace sl::raster {

// glDepthFunc / glStencilFunc comparison (GL 4.5 §17.3.5, §17.3.6).
// For the stencil test the comparison is (ref & mask) FUNC (stored & mask).
enum class CompareFunc : uint8_t {
  Never, Less, Equal, LessEqual, Greater, NotEqual, GreaterEqual, Always
};

// glStencilOp actions (GL 4.5 Table 17.2). Incr/Decr saturate at 0 and 255;
// IncrWrap/DecrWrap wrap modulo 256; Invert flips every bit. The write mask
// then selects which bits of the result are stored.
enum class StencilOp : uint8_t {
  Keep, Zero, Replace, Incr, IncrWrap, Decr, DecrWrap, Invert
};

// One face's stencil state (glStencilFuncSeparate + glStencilOpSeparate +
// glStencilMaskSeparate). Defaults: ALWAYS, ref 0, masks all ones, KEEP x3.
struct StencilFace {
  CompareFunc func = CompareFunc::Always;
  uint8_t ref = 0;          // clamped to [0, 255] as GL clamps to 2^s - 1
  uint8_t readMask = 0xFF;  // glStencilFunc mask
  uint8_t writeMask = 0xFF; // glStencilMask
  StencilOp stencilFail = StencilOp::Keep;  // sfail: stencil test failed
  StencilOp depthFail = StencilOp::Keep;    // dpfail: stencil passed, depth failed
  StencilOp depthPass = StencilOp::Keep;    // dppass: both passed (or no depth test)
  // Extension, not GL 4.5 (modeled on AMD_stencil_operation_extended's
  // glStencilOpValueAMD): Incr, Decr, IncrWrap and DecrWrap step by this
  // value instead of 1 (saturating at 0 and 255, or modulo 256), so one
  // fragment adds or subtracts k. Default 1: GL's behaviour.
  uint8_t opValue = 1;
  bool operator==(const StencilFace&) const = default;
};

// GL_STENCIL_TEST with separate front and back state. Front or back is chosen
// by the polygon's facing (GL 4.5 §17.3.5). When disabled, the stencil buffer
// is neither tested nor modified.
struct StencilState {
  bool enabled = false;
  StencilFace front;
  StencilFace back;
  bool operator==(const StencilState&) const = default;
};

// GL_DEPTH_TEST, glDepthFunc, glDepthMask, GL_DEPTH_CLAMP.
// When the depth test is disabled the depth buffer is not updated either,
// whatever the mask (GL 4.5 §17.3.6). Depth clamp disables near/far clipping
// and clamps the fragment depth to the depth range (GL 4.5 §13.7).
struct DepthState {
  bool testEnabled = false;
  CompareFunc func = CompareFunc::Less;
  bool writeMask = true;
  bool clamp = false;
  bool operator==(const DepthState&) const = default;
};

// GL_POLYGON_OFFSET_FILL with glPolygonOffset(factor, units) (GL 4.5 §14.6.5):
// o = m * factor + r * units, with m the maximum depth slope of the triangle
// and r the minimum resolvable difference of the float32 depth buffer for the
// triangle's largest depth, 2^(e - 23) for exponent e.
struct PolygonOffset {
  bool fillEnabled = false;
  float factor = 0.0f;
  float units = 0.0f;
  bool operator==(const PolygonOffset&) const = default;
};

enum class CullFace : uint8_t { Back, Front, FrontAndBack };  // glCullFace
enum class FrontFace : uint8_t { CounterClockwise, Clockwise };  // glFrontFace

// GL_CULL_FACE. Facing is decided in window coordinates (y up) from the sign
// of the polygon's area (GL 4.5 §14.6.1, equation 14.8).
struct CullState {
  bool enabled = false;
  CullFace face = CullFace::Back;
  FrontFace frontFace = FrontFace::CounterClockwise;
  bool operator==(const CullState&) const = default;
};

// glBlendFuncSeparate factors and glBlendEquationSeparate modes (§17.3.8).
enum class BlendFactor : uint8_t {
  Zero, One, SrcColor, OneMinusSrcColor, DstColor, OneMinusDstColor,
  SrcAlpha, OneMinusSrcAlpha, DstAlpha, OneMinusDstAlpha,
  ConstantColor, OneMinusConstantColor, ConstantAlpha, OneMinusConstantAlpha
};
enum class BlendEquation : uint8_t { Add, Subtract, ReverseSubtract, Min, Max };

// GL_BLEND, applied to every color target. Defaults: off, ONE/ZERO, ADD.
struct BlendState {
  bool enabled = false;
  BlendEquation rgbEquation = BlendEquation::Add;
  BlendEquation alphaEquation = BlendEquation::Add;
  BlendFactor srcRgb = BlendFactor::One;
  BlendFactor dstRgb = BlendFactor::Zero;
  BlendFactor srcAlpha = BlendFactor::One;
  BlendFactor dstAlpha = BlendFactor::Zero;
  glm::vec4 constantColor{0.0f};  // glBlendColor
  bool operator==(const BlendState&) const = default;

  static BlendState alpha();     // src*a + dst*(1-a), the usual "over"
  static BlendState additive();  // src + dst
};

// glColorMask: which channels of every color target are written.
struct ColorMask {
  bool r = true, g = true, b = true, a = true;
  bool operator==(const ColorMask&) const = default;
};

// glClipControl depth mode (GL 4.5 §13.5): the clip volume is
// -w <= z <= w (NegativeOneToOne, GL's default) or 0 <= z <= w (ZeroToOne).
enum class DepthMode : uint8_t { NegativeOneToOne, ZeroToOne };

// glViewport in GL window coordinates (origin at the bottom-left corner).
// width == 0 means "the whole framebuffer".
struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const Viewport&) const = default;
};

// glDepthRange.
struct DepthRange {
  float nearValue = 0.0f, farValue = 1.0f;
  bool operator==(const DepthRange&) const = default;
};

struct RenderState {
  DepthState depth;
  StencilState stencil;
  PolygonOffset polygonOffset;
  CullState cull;
  BlendState blend;
  ColorMask colorMask;
  // Bit i enables GL_CLIP_DISTANCEi: the primitive is clipped to the
  // half-space where the vertex shader's clipDistance[i] >= 0 (§13.5).
  uint8_t clipDistanceEnabled = 0;
  DepthMode depthMode = DepthMode::NegativeOneToOne;
  Viewport viewport;
  DepthRange depthRange;
  bool operator==(const RenderState&) const = default;
};
static_assert(kMaxClipPlanes <= 8, "clipDistanceEnabled is an 8-bit mask");

}  // namespace sl::raster
