#include "raster/render_state.h"

namespace sl::raster {

BlendState BlendState::alpha() {
  BlendState s;
  s.enabled = true;
  s.srcRgb = BlendFactor::SrcAlpha;
  s.dstRgb = BlendFactor::OneMinusSrcAlpha;
  s.srcAlpha = BlendFactor::One;
  s.dstAlpha = BlendFactor::OneMinusSrcAlpha;
  return s;
}

BlendState BlendState::additive() {
  BlendState s;
  s.enabled = true;
  s.srcRgb = s.dstRgb = s.srcAlpha = s.dstAlpha = BlendFactor::One;
  return s;
}

}  // namespace sl::raster
