// What both sides of the llvmpipe peer benchmark (issue 8) draw: one scene,
// one camera, one light, and the geometry and matrices made from them ONCE
// by shadowlab's own code. shadowlab (shadowlab_side.h) and Mesa's llvmpipe
// (gl_peer.h) then render the same world-space vertex arrays with the same
// matrices, so their times and their buffers can be set side by side.
//
// Workloads (each from the scene's first light):
//   depth    2048 x 2048 depth-only pass from the light: fitLightView, depth
//            test LESS with writes, no polygon offset, culling as each
//            material says; the clear is part of the pass.
//   camera   the camera pass (--width x --height) sampling the depth
//            workload's map with one GL LINEAR depth comparison (2x2 PCF,
//            LEQUAL) per fragment; output Lambert * lit fraction. The
//            receiver's light-clip position is a varying, projected per
//            fragment, then moved kReceiverBias towards the light.
//   stencil  the z-fail stencil pass of silhouette volumes with light and
//            dark caps (techniques/shadow_volumes), after an untimed depth
//            prepass of the scene from the camera: stencil clear + volumes.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/passes.h"
#include "pipeline/scene.h"
#include "raster/render_state.h"
#include "techniques/light_depth_map.h"
#include "techniques/shadow_volumes/volume_geometry.h"
#include "techniques/technique.h"
#include "tools/cli_common.h"

namespace sl::peer {

inline constexpr int kMapSize = 2048;
// The receiver's depth bias, in window depth units of the light's map,
// subtracted before the comparison on both sides.
inline constexpr float kReceiverBias = 5e-4f;
// The stencil workload's prepass pulls every surface this far towards the
// eye in NDC z (clip z -= nudge * clip w, in both vertex shaders). Why: a
// light cap lies exactly on its own surface, and two implementations cannot
// be asked to tie that depth test the same way (shadowlab's technique
// decides it from G-buffer ids instead). Nudged, a cap always fails the
// depth test on its own surface: counted behind it, the surface taken as
// just outside its own volume, as the technique takes it.
inline constexpr float kPrepassNudgeNdc = 1e-5f;

struct Inputs {
  Scene scene;
  FrameRequest request;                 // camera, image size; request.scene -> scene
  Light light;                          // the scene's first light
  std::vector<DrawItem> items;          // opaque and masked meshes (blended ones are left out)
  LightView lightView;                  // fitLightView(scene, light, kMapSize)
  glm::mat4 cameraClipFromWorld{1.0f};
  glm::vec4 lightVector{0.0f};          // towards the light: (-direction, 0), or (position, 1)
  volumes::VolumeGeometry volumes;      // silhouette volumes, light and dark caps, every mesh
  float eyePlaneW = 0.0f;               // clip distance 0 = clip.w - eyePlaneW (the technique's)
};

// Loads the scene (path or builtin:NAME) and builds everything above.
// Throws UsageError / InputError with a one-line message.
std::unique_ptr<Inputs> makeInputs(const cli::ViewFlags& view);

// The GL state of each pass, as shadowlab states it (GL 4.5 terms); the
// peer sets the same in GL calls.
raster::RenderState depthPassState();    // LESS, writes on (culling per material)
raster::RenderState stencilPassState();  // z-fail: see shadow_volume.cpp's table

// What a workload left in its buffers, in shadowlab's row order (row 0 at
// the top): window depth, the camera pass's shade (Lambert * lit), stencil.
struct Planes {
  int width = 0, height = 0;
  std::vector<float> depth;
  std::vector<float> shade;
  std::vector<uint8_t> stencil;
};

// Lambert * lit fraction at one fragment, given the interpolated world
// position, normal and light-clip position: the camera workload's shader,
// written once here for shadowlab and once in GLSL (gl_peer.cpp).
// Inline, so that the shader's loop over a run vectorises it: both
// directions are computed and one is selected, since the compiler does not
// vectorise a loop that branches.
inline float toLightLambert(const glm::vec4& lightVector, const glm::vec3& pWorld, const glm::vec3& normal) {
  const glm::vec3 toPoint = glm::normalize(glm::vec3(lightVector) - pWorld);
  const glm::vec3 toLight = lightVector.w == 0.0f ? glm::vec3(lightVector) : toPoint;
  return std::max(0.0f, glm::dot(glm::normalize(normal), toLight));
}

}  // namespace sl::peer
