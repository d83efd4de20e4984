// planar-reflection: planar mirrors through the stencil, by reflected
// geometry or by a reflected camera (the lecture's "Reflections": "Assume
// plane is z = 0, then apply a scaling matrix S(1, 1, -1)" and "Or reflect
// camera position instead of the object").
//
// The frame itself is the `shadows` technique's frame of the scene (any
// shadow technique of the project). Then, for every pixel of every mirror:
//
// method=geometry, the lecture's four steps:
//   1. The scene into the stencil: each mirror writes its own value where it
//      is the visible surface, everything else 0 (REPLACE on depth pass).
//   2. Per mirror, with depth cleared: the scene transformed by the mirror's
//      reflection matrix (pipeline: R = I - 2 n n^T with translation -2 d n;
//      S(1, 1, -1) for z = 0), seen by the real camera, into a G-buffer
//      masked by stencil EQUAL that mirror's value. R turns front faces into
//      back faces, so the front face is flipped to clockwise (the lecture's
//      "use front face culling"). A user clip plane in the mirror's plane
//      removes what lies behind the mirror, which R would bring in front of
//      it. The G-buffer keeps the reflected surfaces' own world positions,
//      so they are lit by the lights as they are: lighting R p with the
//      reflected light R L is lighting p with L (R is an isometry).
//      Shadows: unshadowed, shadow-map (the light depth maps of the scene)
//      or raytraced-shadow, on those points.
//   3. The mirror drawn semi-transparent over its reflection
//      (mirror_opacity, reflections/mirrors.h).
//   4. The scene as normal: the `shadows` frame.
// method=camera: per mirror, the camera reflected with its axes
// (reflectCamera: the right-handed camera whose image, mirrored left to
// right, is the reflected camera's), a user clip plane in the mirror's
// plane that cuts away what lies between the mirror and the reflected
// camera, the `shadows` technique rendered from it (any technique, with its
// own shadows and blended surfaces), and its pixels kept where the stencil
// holds the mirror's value.
//
// Recursion (depth > 1, a mirror seen in a mirror) uses nested stencil
// values: each level owns 8 / depth bits of the stencil, the bits of the
// levels above select the pixels (read mask), and a level writes the mirror
// it sees into its own bits (write mask). With method=camera the reflected
// view is itself a planar-reflection of depth - 1.
//
// Expected artifacts: none beyond the fill rule (mirroring the image turns
// the top-left rule into a top-right one) and interpolation; blended
// surfaces appear in method=camera's reflection only.
#pragma once

#include "techniques/technique.h"

namespace sl {

class PlanarReflectionTechnique : public Technique {
 public:
  std::string_view name() const override { return "planar-reflection"; }
  std::string_view summary() const override {
    return "planar mirrors through the stencil: reflected geometry or reflected camera with a user clip plane";
  }
  std::vector<TechniqueParameter> parameters() const override;
  bool drawsReflections() const override { return true; }
  void prepareScene(Scene& scene, const ParameterSet& parameters) const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
