// The peer: the three workloads of peer_inputs.h drawn by OpenGL 4.5 core
// on Mesa's llvmpipe, offscreen: EGL's surfaceless platform
// (EGL_MESA_platform_surfaceless), a context without a config or surface
// (EGL_KHR_no_config_context, EGL_KHR_surfaceless_context), framebuffer
// objects for every target. The same vertex arrays and matrices as
// shadowlab's side, uploaded once; each run() is glClear + draws + glFinish.
#pragma once

#include <memory>
#include <string>

#include "tools/peer/peer_inputs.h"

namespace sl::peer {

// The context could not be made, or it is not llvmpipe (exit 2).
struct PeerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class GlPeer {
 public:
  // Sets LP_NUM_THREADS=threads (and asks Mesa for its software driver)
  // before eglInitialize, makes the context current, checks GL_RENDERER
  // names llvmpipe, uploads the inputs.
  GlPeer(const Inputs& inputs, int threads);
  ~GlPeer();
  GlPeer(const GlPeer&) = delete;
  GlPeer& operator=(const GlPeer&) = delete;

  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }

  void runDepth();
  void runCamera();       // samples the depth texture of the last runDepth
  void prepareStencil();  // the untimed prepass
  void runStencil();

  // Read back with glReadPixels, rows turned to shadowlab's order.
  Planes depthPlanes();
  Planes cameraPlanes();
  Planes stencilPlanes();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string renderer_, version_;
};

}  // namespace sl::peer
