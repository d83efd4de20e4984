#include "techniques/raytraced_shadow.h"

#include "pipeline/passes.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/unshadowed.h"

namespace sl {

void RaytracedShadowTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet&,
                                      Frame& frame) const {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);

  // Pass 1: the camera's G-buffer, the points the rays leave from.
  raster::Framebuffer& gbuffer = drawCameraGBuffer(context, request, items, frame);

  // Pass 2: the truth's hard-shadow rays from those very points. No
  // crossings, no area samples: only the ray to each light's centre. The
  // truth's rows run on as many threads as the rasterizer's (its bytes do
  // not depend on the count).
  truth::TruthOptions options;
  options.lightRadius = 0.0f;
  options.crossings = false;
  options.threads = rasterizer.config().threads;
  const truth::GroundTruth groundTruth(scene);
  truth::TruthFrame rays = groundTruth.compute(frame, request.camera, request.lights, options);
  frame.visibility = std::move(rays.visibility);
  // The first occluder is the caster (the diff report's acne test).
  if (request.recordShadowCasters) frame.shadowCaster = std::move(rays.blockerMesh);

  // Pass 3: shading.
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawCameraBlendedSurfaces(context, request, items, gbuffer, frame);
}

}  // namespace sl
