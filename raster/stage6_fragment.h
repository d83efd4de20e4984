// Stage 6: per-fragment operations, in GL 4.5 chapter 17 order:
// stencil test (§17.3.5), depth test (§17.3.6), stencil update, depth write,
// blending (§17.3.8), color write mask (§17.4.2).
// Small pure functions, so the tile loop (stage5) reads as the spec does.
#pragma once

#include <algorithm>
#include <cstdint>

#include <glm/vec4.hpp>

#include "raster/render_state.h"

namespace sl::raster {

// The comparison shared by the stencil and depth tests. For the stencil test
// GL compares (ref & mask) FUNC (stored & mask): the incoming value is on the
// left. For the depth test the incoming depth is on the left.
template <typename T>
inline bool compare(CompareFunc func, T incoming, T stored) {
  switch (func) {
    case CompareFunc::Never: return false;
    case CompareFunc::Less: return incoming < stored;
    case CompareFunc::Equal: return incoming == stored;
    case CompareFunc::LessEqual: return incoming <= stored;
    case CompareFunc::Greater: return incoming > stored;
    case CompareFunc::NotEqual: return incoming != stored;
    case CompareFunc::GreaterEqual: return incoming >= stored;
    case CompareFunc::Always: return true;
  }
  return false;
}

inline bool stencilTest(const StencilFace& face, uint8_t stored) {
  return compare<uint8_t>(face.func, uint8_t(face.ref & face.readMask),
                          uint8_t(stored & face.readMask));
}

// GL 4.5 Table 17.2, then the write mask: only the bits set in writeMask are
// replaced by the op's result. The increments and decrements step by the
// face's opValue (1 in GL; see StencilFace).
inline uint8_t applyStencilOp(StencilOp op, const StencilFace& face, uint8_t stored) {
  uint8_t result = stored;
  const int step = face.opValue;
  switch (op) {
    case StencilOp::Keep: result = stored; break;
    case StencilOp::Zero: result = 0; break;
    case StencilOp::Replace: result = face.ref; break;
    case StencilOp::Incr: result = uint8_t(std::min(int(stored) + step, 0xFF)); break;
    case StencilOp::IncrWrap: result = uint8_t(int(stored) + step); break;
    case StencilOp::Decr: result = uint8_t(std::max(int(stored) - step, 0)); break;
    case StencilOp::DecrWrap: result = uint8_t(int(stored) - step); break;
    case StencilOp::Invert: result = uint8_t(~stored); break;
  }
  return uint8_t((stored & ~face.writeMask) | (result & face.writeMask));
}

inline float blendFactor(BlendFactor f, int channel, const glm::vec4& src, const glm::vec4& dst,
                         const glm::vec4& constant) {
  switch (f) {
    case BlendFactor::Zero: return 0.0f;
    case BlendFactor::One: return 1.0f;
    case BlendFactor::SrcColor: return src[channel];
    case BlendFactor::OneMinusSrcColor: return 1.0f - src[channel];
    case BlendFactor::DstColor: return dst[channel];
    case BlendFactor::OneMinusDstColor: return 1.0f - dst[channel];
    case BlendFactor::SrcAlpha: return src.a;
    case BlendFactor::OneMinusSrcAlpha: return 1.0f - src.a;
    case BlendFactor::DstAlpha: return dst.a;
    case BlendFactor::OneMinusDstAlpha: return 1.0f - dst.a;
    case BlendFactor::ConstantColor: return constant[channel];
    case BlendFactor::OneMinusConstantColor: return 1.0f - constant[channel];
    case BlendFactor::ConstantAlpha: return constant.a;
    case BlendFactor::OneMinusConstantAlpha: return 1.0f - constant.a;
  }
  return 0.0f;
}

inline float blendEquation(BlendEquation eq, float s, float sFactor, float d, float dFactor) {
  switch (eq) {
    case BlendEquation::Add: return s * sFactor + d * dFactor;
    case BlendEquation::Subtract: return s * sFactor - d * dFactor;
    case BlendEquation::ReverseSubtract: return d * dFactor - s * sFactor;
    // MIN and MAX ignore the factors (GL 4.5 Table 17.1).
    case BlendEquation::Min: return std::min(s, d);
    case BlendEquation::Max: return std::max(s, d);
  }
  return s;
}

// Float color targets are not clamped before or after blending (§17.3.8:
// clamping applies to fixed-point buffers only).
inline glm::vec4 blend(const BlendState& b, const glm::vec4& src, const glm::vec4& dst) {
  if (!b.enabled) return src;
  glm::vec4 out;
  for (int c = 0; c < 3; ++c) {
    out[c] = blendEquation(b.rgbEquation, src[c], blendFactor(b.srcRgb, c, src, dst, b.constantColor),
                           dst[c], blendFactor(b.dstRgb, c, src, dst, b.constantColor));
  }
  out.a = blendEquation(b.alphaEquation, src.a, blendFactor(b.srcAlpha, 3, src, dst, b.constantColor),
                        dst.a, blendFactor(b.dstAlpha, 3, src, dst, b.constantColor));
  return out;
}

inline glm::vec4 applyColorMask(const ColorMask& m, const glm::vec4& incoming, const glm::vec4& stored) {
  return {m.r ? incoming.r : stored.r, m.g ? incoming.g : stored.g, m.b ? incoming.b : stored.b,
          m.a ? incoming.a : stored.a};
}

}  // namespace sl::raster
