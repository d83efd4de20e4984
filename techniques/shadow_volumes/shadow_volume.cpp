#include "techniques/shadow_volumes/shadow_volume.h"

#include <string>

#include "pipeline/blended_pass.h"
#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "techniques/shadow_volumes/volume_geometry.h"
#include "techniques/unshadowed.h"

namespace sl {

using volumes::VolumeMode;

std::vector<TechniqueParameter> ShadowVolumeTechnique::parameters() const {
  return {
      {"counting", "zfail", "zpass or zfail", "stencil counting: on depth pass from the eye, or on depth fail to infinity"},
      {"volume", "general", "triangles, silhouette or general",
       "volume geometry: every light-facing triangle, silhouette edges (closed meshes), or edge counters (any mesh)"},
      {"eye_correction", "1", "0 or 1", "zpass: start the count at the number of volumes containing the eye"},
  };
}

namespace {

struct Settings {
  bool zfail = true;
  VolumeMode mode = VolumeMode::General;
  bool eyeCorrection = true;
};

Settings settingsFrom(const ParameterSet& parameters) {
  Settings s;
  const std::string counting = parameters.text("counting");
  if (counting != "zpass" && counting != "zfail")
    throw InputError("shadow-volume: counting must be 'zpass' or 'zfail', not '" + counting + "'");
  s.zfail = counting == "zfail";
  s.mode = volumes::volumeModeFromName(parameters.text("volume"));
  const float eye = parameters.number("eye_correction");
  if (eye != 0.0f && eye != 1.0f) throw InputError("shadow-volume: eye_correction must be 0 or 1");
  s.eyeCorrection = eye == 1.0f;
  return s;
}

// ---- The stencil pass's states (one table row per counting method) --------------

raster::RenderState stencilPassState(bool zfail) {
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  state.depth.writeMask = false;
  // Depth clamp turns off far clipping (the volumes reach infinity); it
  // turns off near clipping too, but geometry is then cut only at w > 0,
  // whose new vertices lose w's sign to rounding: the user clip plane 0 is
  // the near plane again (see drawVolume).
  state.depth.clamp = true;
  state.clipDistanceEnabled = 1;
  state.colorMask = {false, false, false, false};
  state.stencil.enabled = true;
  // Front faces enter a volume, back faces leave it. z-pass counts the faces
  // in front of the surface; z-fail those behind it, with the signs reversed.
  if (zfail) {
    state.stencil.front.depthFail = raster::StencilOp::DecrWrap;
    state.stencil.back.depthFail = raster::StencilOp::IncrWrap;
  } else {
    state.stencil.front.depthPass = raster::StencilOp::IncrWrap;
    state.stencil.back.depthPass = raster::StencilOp::DecrWrap;
  }
  return state;
}

// ---- Geometry per light -----------------------------------------------------------

std::vector<volumes::WeldedMesh> weldScene(const Scene& scene) {
  std::vector<volumes::WeldedMesh> welded;
  welded.reserve(scene.meshes.size());
  for (const MeshInstance& mesh : scene.meshes) welded.push_back(volumes::weldMesh(mesh.positions, mesh.indices));
  return welded;
}

volumes::VolumeGeometry sceneVolume(std::span<const volumes::WeldedMesh> meshes, const Light& light,
                                    const Settings& s) {
  volumes::VolumeGeometry geometry;
  const volumes::ExtrusionLight extrusion = volumes::extrusionLightOf(light);
  const volumes::Caps caps = s.zfail ? volumes::Caps::LightAndDark : volumes::Caps::Light;
  for (size_t m = 0; m < meshes.size(); ++m)
    volumes::appendVolume(meshes[m], int32_t(m), extrusion, s.mode, caps, geometry);
  return geometry;
}

uint8_t stencilClearValue(std::span<const volumes::WeldedMesh> meshes, const Light& light, const Settings& s,
                          const glm::vec3& eyeWorld) {
  if (s.zfail || !s.eyeCorrection) return 0;
  const volumes::ExtrusionLight extrusion = volumes::extrusionLightOf(light);
  int count = 0;
  for (const volumes::WeldedMesh& mesh : meshes)
    count += volumes::volumesContaining(mesh, extrusion, s.mode, glm::dvec3(eyeWorld));
  return uint8_t(unsigned(count) & 0xFFu);  // the stencil counts modulo 256
}

// Draws volume triangles from the camera; clip distance 0 is the near
// plane computed as the clipper computes it for the G-buffer (z + w, GL's
// -1..1 depth mode), so a cap cut by it is cut at the same vertices.
void drawVolume(raster::Rasterizer& rasterizer, raster::Framebuffer& target, const volumes::VolumeGeometry& geometry,
                std::span<const uint32_t> indices, const glm::mat4& clipFromWorld, const raster::RenderState& state,
                raster::FragmentShader fragmentShader = {}) {
  if (indices.empty()) return;
  raster::DrawCall call;
  call.state = state;
  call.vertexCount = uint32_t(geometry.vertices.size());
  call.indices = indices;
  static_assert(raster::DepthMode{} == raster::DepthMode::NegativeOneToOne);
  call.vertexShader = [&geometry, clipFromWorld](uint32_t i, raster::VertexOut& out) {
    out.clip = clipFromWorld * geometry.vertices[i];
    out.clipDistance[0] = out.clip.z + out.clip.w;
  };
  call.shaderMayDiscard = bool(fragmentShader);
  call.fragmentShader = std::move(fragmentShader);
  rasterizer.draw(target, std::move(call));
}

// A light cap at the pixels of the very triangle it lies on: its depth
// equals the surface's only up to clipping rounding (the G-buffer is clipped
// at the far plane, the volumes are not), so the depth test cannot decide.
// The pixel's own triangle is no occluder (as in the truth): the surface is
// taken as just outside the triangle's volume, on the eye's side. A cap seen
// from the front (the volume lies beyond the surface) then counts as behind
// the surface, one seen from the back (the eye ray comes from inside the
// volume) as in front of it. The caps are drawn twice: with the depth test
// where the cap is not the pixel's own triangle (ownTriangle false), and
// with that fixed outcome where it is (true).
raster::FragmentShader capFragments(const volumes::VolumeGeometry& geometry, const Frame& frame, bool ownTriangle) {
  return [&geometry, &frame, ownTriangle](const raster::FragmentIn& in, raster::FragmentOut&) {
    const size_t p = size_t(in.y) * size_t(frame.width) + size_t(in.x);
    const std::array<int32_t, 2>& source = geometry.capSource[in.primitiveId];
    return (source[0] == frame.meshId[p] && source[1] == frame.primitiveId[p]) == ownTriangle;
  };
}

// The own-triangle cap draw: every fragment passes the depth test, and
// each face gets the op of its fixed outcome.
raster::RenderState ownCapState(bool zfail) {
  raster::RenderState state = stencilPassState(zfail);
  state.depth.func = raster::CompareFunc::Always;
  if (zfail) {
    state.stencil.front.depthPass = raster::StencilOp::DecrWrap;  // behind: its depth-fail op
    state.stencil.back.depthPass = raster::StencilOp::Keep;       // in front: no op
  } else {
    state.stencil.front.depthPass = raster::StencilOp::Keep;  // behind: no op
  }                                                           // in front: back faces' DECR_WRAP
  return state;
}

// Steps 2 and 3 for one light: the stencil of `gbuffer` holds its counts.
void countVolumes(RenderContext& context, const FrameRequest& request, std::span<const volumes::WeldedMesh> meshes,
                  const Light& light, const Settings& s, const Frame& frame, raster::Framebuffer& gbuffer) {
  raster::ClearValues clear;
  clear.clearColor = clear.clearDepth = false;
  clear.stencil = stencilClearValue(meshes, light, s, request.camera.eye);
  context.rasterizer.clear(gbuffer, clear);
  const volumes::VolumeGeometry geometry = sceneVolume(meshes, light, s);
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  drawVolume(context.rasterizer, gbuffer, geometry, geometry.sides, clipFromWorld, stencilPassState(s.zfail));
  drawVolume(context.rasterizer, gbuffer, geometry, geometry.caps, clipFromWorld, stencilPassState(s.zfail),
             capFragments(geometry, frame, false));
  drawVolume(context.rasterizer, gbuffer, geometry, geometry.caps, clipFromWorld, ownCapState(s.zfail),
             capFragments(geometry, frame, true));
  context.rasterizer.finish();  // the geometry dies here: every draw is done
}

}  // namespace

void ShadowVolumeTechnique::render(RenderContext& context, const FrameRequest& request,
                                   const ParameterSet& parameters, Frame& frame) const {
  const Settings s = settingsFrom(parameters);
  const std::vector<DrawItem> items = makeDrawList(*request.scene);
  const std::vector<volumes::WeldedMesh> meshes = weldScene(*request.scene);

  // Pass 1: the camera's G-buffer, whose depth the stencil passes test against.
  raster::Framebuffer& gbuffer = drawCameraGBuffer(context, request, items, frame);
  const size_t lightCount = request.lights.size();
  const int width = frame.width;

  for (size_t l = 0; l < lightCount; ++l) {
    // Passes 2 and 3: clear and count.
    countVolumes(context, request, meshes, request.lights[l], s, frame, gbuffer);
    // Pass 4: lit where the count is zero (each row writes its own pixels).
    const std::vector<uint8_t>& stencil = gbuffer.stencil();
    context.rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        frame.visibility[p * lightCount + l] = stencil[p] == 0 ? 1.0f : 0.0f;
      }
    });
    if (l == 0) frame.stencil = stencil;
  }
  shadeLambert(context.rasterizer, gbuffer, request.lights, frame);
  drawBlendedSurfaces(context, items, cameraClipFromWorld(request), request.camera.eye, request.lights, gbuffer,
                      frame);
}

}  // namespace sl
