// shadow-volume: stencil shadow volumes (Crow 1977; Heidmann 1991 for the
// stencil counting; z-fail: Bilodeau and Songy 1999, Carmack 2000; the
// counting method for open and non-manifold meshes: Bergeron 1986), as the
// lecture describes them ("Shadow Volumes", "Z-fail", "Merging shadow
// volumes"). Volume geometry: techniques/shadow_volumes/volume_geometry.h.
//
// Passes, per light (every light is shadowed; volumes ignore a spot light's
// cone and a light's range, which the shading applies):
//   1. The camera's G-buffer with depth (the "ambient pass"), once.
//   2. Stencil clear: 0, or for z-pass with eye_correction=1 the number of
//      volumes that contain the eye (computed on the CPU), modulo 256.
//   3. Stencil pass into the G-buffer's depth/stencil: depth test LESS on,
//      depth and colour writes off, no culling, depth clamp on (no far
//      clipping, depth clamped to [0, 1]: the volumes reach infinity) with
//      user clip plane 0 at view depth near/1000 (depth clamp also drops near
//      clipping, and cutting at w > 0 instead loses w's sign to rounding),
//      one draw of every side quad through the separate front/back state:
//        zpass  front faces INCR_WRAP, back faces DECR_WRAP on depth pass
//        zfail  back faces INCR_WRAP, front faces DECR_WRAP on depth fail
//      then the caps in the same state: z-fail the light and dark caps,
//      z-pass the light caps alone (a caster the G-buffer culls, single-sided
//      and seen from behind, lets the eye ray into its volume through its
//      light cap). At the pixels of its own triangle a light cap's depth
//      test is fixed instead (a second draw, depth test ALWAYS and per-face
//      ops; equal depths do not survive the different clipping): seen from
//      the front it is behind the surface, from the back in front of it, so
//      the pixel's own triangle is no occluder, as in the truth.
//   4. Visibility 1 where the stencil is 0, 0 elsewhere (a nonzero count is
//      shadow in every mode), then the shared Lambert shading and blended
//      surfaces.
// mixed counts each mesh's volume by z-fail when it may reach the camera's
// near-plane rectangle (its bounding box meets the hull of the rectangle and
// the light, volume_geometry.h) and by z-pass otherwise (bgfx's example 14
// offers the same choice): the counts are z-fail's, without the dark caps of
// the volumes that stay clear of the near plane, and no eye correction.
// renderShadowVolumes returns the fill (fragments covered by sides and caps);
// with FrameRequest::recordStencilFill, Frame::stencilFill holds it per pixel.
// z-pass counts from view depth near/1000, not from the near plane: the eye
// correction (volumes holding the eye point) is then exact unless a volume
// face passes within near/1000 of the eye (with the near plane, a face
// between the eye and it made 8.6 % of zdm2's inside view false).
// Frame::stencil holds the stencil of the request's stencilLight: the light
// the Embree truth counts crossings for (TruthOptions::crossingsLight in
// pipeline/truth/ground_truth.h; `shadowlab diff` sets both to the judged
// light). Expected counts per volume
// mode for `shadowlab diff --stencil-count`: triangles and silhouette
// "closed" (light-facing crossings), general "triangles" (every crossing).
//
// Parameters (units):
//   counting          zpass, zfail or mixed (default zfail)
//   volume            triangles, silhouette or general (default general)
//   eye_correction    0 or 1: zpass offsets the stencil clear by the volumes
//                     containing the eye (default 1; 0 shows the error)
//   multiplicity      repeat or add_k: a general-method quad of multiplicity
//                     k is drawn k times with INCR_WRAP/DECR_WRAP (GL), or
//                     once per k with the stencil stage's operation value k
//                     (raster/render_state.h StencilFace::opValue, this
//                     project's extension); the counts are identical (default repeat)
//   cull              0 or 1: caster culling (Lloyd et al. 2004): triangles
//                     wholly in shadow in a coarse depth map from the light
//                     (512 texels a side, fitLightView), and general
//                     volumes' away-facing triangles of closed meshes, make no
//                     volume; not for silhouette volumes (default 0)
//   clamp             0 or 1: receiver culling and clamping (Lloyd et al.
//                     2004; Eisemann and Decoret 2006; Stich et al. 2007):
//                     each volume ends just beyond the farthest visible point
//                     in its footprint, and triangles with none beyond them
//                     make no volume (silhouette volumes: clamped only)
//                     (default 0)
//   With cull or clamp on, the volumes are shorter or missing where no
//   visible point needs them (techniques/shadow_volumes/volume_culling.h):
//   the lit/shadowed answer is the same, but the stencil no longer holds the
//   Embree crossing counts. z-pass then also draws the finite dark caps, and
//   leaves whole the meshes whose volumes hold the eye (its correction
//   counts infinite volumes). ShadowVolumeFill counts what each test removed.
// Expected artifacts: count errors of one along mesh edges, where a volume
// face passes through the very surface and the rasterizer and the truth
// decide the touching pixel differently (also where an eye ray grazes an
// edge shared by several volume faces); silhouette volumes are wrong on
// open and non-manifold meshes (missing or unclosed volumes); z-pass without
// the correction inverts the shadow where the eye is inside volumes;
// alpha-masked texels cast the whole triangle's shadow (the truth lets
// light through them). Frame::shadowCaster is not filled.
#pragma once

#include "techniques/technique.h"

namespace sl {

class ShadowVolumeTechnique : public Technique {
 public:
  std::string_view name() const override { return "shadow-volume"; }
  std::string_view summary() const override {
    return "stencil shadow volumes, z-pass, z-fail or mixed, from every light-facing triangle, silhouette edges, "
           "or Bergeron's edge counters for open meshes";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

// The stencil passes' fill, summed over lights: what shadow volumes cost
// (the lecture's overdraw) and what mixed counting saves in caps.
struct ShadowVolumeFill {
  int64_t sideFragments = 0;  // pixel centres covered by side quads
  int64_t capFragments = 0;   // pixel centres covered by light and dark caps
  int64_t stencilWrites = 0;  // fragments that changed a stencil value
  int64_t sideQuads = 0;      // quads drawn, multiplicities included
  int zpassMeshes = 0, zfailMeshes = 0;  // meshes counted each way
  // cull=1 and clamp=1 (volume_culling.h): volume triangles culled by each
  // test, and welded vertices whose extrusion was clamped to a finite reach.
  int64_t culledInShadow = 0, culledNoReceiver = 0, clampedVertices = 0;
};

// ShadowVolumeTechnique::render, returning the fill.
ShadowVolumeFill renderShadowVolumes(RenderContext& context, const FrameRequest& request,
                                     const ParameterSet& parameters, Frame& frame);

}  // namespace sl
