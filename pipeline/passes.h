// The passes techniques compose: a geometry pass into a G-buffer, a
// depth-only pass (as a shadow map is drawn), and deferred Lambert shading.
//
// Every technique's camera view starts from the same G-buffer, so that the
// visible point at each pixel (world position, face normal, triangle) is the
// same for every technique and for the ground truth: a difference between two
// techniques is then a difference in light visibility alone.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/frame.h"
#include "pipeline/scene.h"
#include "raster/rasterizer.h"

namespace sl {

// One instance to draw with its material, and the id that the G-buffer
// records for it.
struct DrawItem {
  const MeshInstance* mesh = nullptr;
  const Material* material = nullptr;
  const Texture* baseColorTexture = nullptr;  // nullptr: none
  int32_t meshId = 0;
  // World-space face normal of each triangle, CCW front (computed once).
  std::vector<glm::vec3> faceNormals;
};

// The scene's meshes in order; meshId is the index into scene.meshes.
std::vector<DrawItem> makeDrawList(const Scene& scene);
// A draw item for geometry that is not part of the scene (a technique's own
// floor, for example), with the given id.
DrawItem makeDrawItem(const MeshInstance& mesh, const Material& material, int32_t meshId);

// The varyings of a surface pass: world position, shading normal, TEXCOORD_0.
inline constexpr int kSurfaceVaryingPosition = 0, kSurfaceVaryingNormal = 3, kSurfaceVaryingUv = 6,
                     kSurfaceVaryingCount = 8;

// A user clip plane in world space (a, b, c, d): geometry is kept where
// a x + b y + c z + d >= 0 (gl_ClipDistance[0], GL 4.5 §13.5). All zero:
// no clipping. A planar reflection keeps what lies in front of its mirror.
using ClipPlane = glm::vec4;
inline bool clipPlaneEnabled(const ClipPlane& plane) { return plane != ClipPlane(0.0f); }

// The vertex shader of a surface pass: clip position plus those varyings,
// and the clip distance to `clipPlane` when it is enabled (the draw's state
// must then enable clip distance 0: see enableClipPlane).
// The mesh must outlive the draw.
raster::VertexShader surfaceVertexShader(const MeshInstance& mesh, const glm::mat4& clipFromWorld,
                                         const ClipPlane& clipPlane = ClipPlane(0.0f));
// Enables GL_CLIP_DISTANCE0 in `state` when the plane is enabled.
void enableClipPlane(const ClipPlane& clipPlane, raster::RenderState& state);

// GL state for an opaque surface of this material: depth test LESS with
// writes, back faces culled unless the material is double-sided (glTF 2.0
// §3.9.5), counter-clockwise front faces.
raster::RenderState opaqueSurfaceState(const Material& material);

// The G-buffer's color targets.
enum GBufferTarget : int {
  kGBufferAlbedo = 0,     // base color (linear) times texture, a = coverage
  kGBufferPosition = 1,   // world position, w = 1 covered
  kGBufferNormal = 2,     // face normal turned towards the eye, w = mesh id
  kGBufferShading = 3,    // interpolated shading normal, w = primitive id
  kGBufferTargetCount = 4
};

raster::FramebufferDesc gbufferDesc(int width, int height);

// Lets a technique change the state of one item (a stencil mark for a
// receiver, say) before it is drawn.
using StateAdjuster = std::function<void(const DrawItem& item, raster::RenderState& state)>;

// Clears the G-buffer (gbufferDesc), then draws the items into it as seen through
// clipFromWorld from eyeWorld. Alpha-masked materials discard below their
// cutoff (glTF 2.0 §3.9.4); blended materials are left out: they are not the
// surface a technique shades, and are drawn over the result by
// drawBlendedSurfaces (pipeline/blended_pass.h).
// With an enabled clipPlane, only what lies on its positive side is drawn.
// drawSurfaces draws the same into the G-buffer without clearing it first
// (a planar reflection's passes, masked by the stencil).
void drawSurfaces(raster::Rasterizer& rasterizer, raster::Framebuffer& gbuffer, std::span<const DrawItem> items,
                  const glm::mat4& clipFromWorld, const glm::vec3& eyeWorld, const StateAdjuster& adjust = {},
                  const ClipPlane& clipPlane = ClipPlane(0.0f));
void drawGBuffer(raster::Rasterizer& rasterizer, raster::Framebuffer& gbuffer, std::span<const DrawItem> items,
                 const glm::mat4& clipFromWorld, const glm::vec3& eyeWorld, const StateAdjuster& adjust = {},
                 const ClipPlane& clipPlane = ClipPlane(0.0f));

// Depth-only pass: every item's triangles, positions only, in the given state
// (culling follows each material unless the state's cull is already enabled).
void drawDepthOnly(raster::Rasterizer& rasterizer, raster::Framebuffer& target, std::span<const DrawItem> items,
                   const glm::mat4& clipFromWorld, const raster::RenderState& state);

// Fills `frame` (reusing its memory) with the G-buffer's surface planes
// (position, normal, ids, depth) for lightCount lights, visibility all 1.
void frameFromGBuffer(raster::Rasterizer& rasterizer, const raster::Framebuffer& gbuffer, int lightCount, Frame& frame);

// Deferred shading into frame.color: albedo * (ambient + (1 - ambient) *
// mean over lights of visibility * max(0, n . l) * spot factor), background
// a constant sky color. Light units are ignored on purpose: the tool shows
// where light reaches, and every light gets the same weight.
struct ShadingOptions {
  float ambient = 0.15f;
  glm::vec4 background{0.55f, 0.62f, 0.72f, 1.0f};
};
void shadeLambert(raster::Rasterizer& rasterizer, const raster::Framebuffer& gbuffer, std::span<const Light> lights,
                  Frame& frame, const ShadingOptions& options = {});

// The irradiance factor of that shading at one point: ambient + (1 - ambient)
// * mean over lights of visibility[l] * max(0, n . l) * spot factor.
// visibility may be nullptr (every light visible).
float lambertIrradiance(std::span<const Light> lights, const glm::vec3& pWorld, const glm::vec3& normal,
                        const float* visibility, float ambient);

// Unit vector from a surface point towards the light, and whether the point
// is inside the light's cone and range (spot and point lights).
glm::vec3 directionToLight(const Light& light, const glm::vec3& pWorld);
float spotFactor(const Light& light, const glm::vec3& pWorld);

}  // namespace sl
