// shadowlab's side of the peer benchmark: the three workloads of
// peer_inputs.h drawn with raster::Rasterizer, each run() one timed pass.
#pragma once

#include "raster/framebuffer.h"
#include "raster/rasterizer.h"
#include "techniques/light_depth_map.h"
#include "techniques/pcf.h"
#include "tools/peer/peer_inputs.h"

namespace sl::peer {

class ShadowlabSide {
 public:
  ShadowlabSide(const Inputs& inputs, int threads);

  // depth: clear + every mesh into the light's 2048 x 2048 depth map.
  void runDepth();
  // camera: clear + every mesh shaded with one LINEAR comparison against
  // the map of the last runDepth (copied by prepareCamera, untimed).
  void prepareCamera();
  void runCamera();
  // stencil: the untimed prepass (prepareStencil), then per run the stencil
  // clear + the volumes' sides and caps.
  void prepareStencil();
  void runStencil();

  // The rasterizer's counters since the last resetStats (every run adds the same).
  void resetStats() { rasterizer_.resetStats(); }
  const raster::RasterStats& stats() const { return rasterizer_.stats(); }

  Planes depthPlanes() const;
  Planes cameraPlanes() const;
  Planes stencilPlanes() const;

 private:
  const Inputs& in_;
  raster::Rasterizer rasterizer_;
  raster::Framebuffer mapTarget_, cameraTarget_, stencilTarget_;
  LightDepthMap map_;
  PcfFilter oneTap_;  // kernel 1, grid: one GL LINEAR comparison
};

}  // namespace sl::peer
