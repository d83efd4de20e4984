#include "techniques/shadow_volumes/shadow_volume.h"

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "techniques/shadow_volumes/volume_culling.h"
#include "techniques/shadow_volumes/volume_geometry.h"
#include "techniques/unshadowed.h"

namespace sl {

using volumes::VolumeMode;

std::vector<TechniqueParameter> ShadowVolumeTechnique::parameters() const {
  return {
      {"counting", "zfail", "zpass, zfail or mixed",
       "stencil counting: on depth pass from the eye, on depth fail to infinity, or per mesh zpass unless its "
       "volume may reach the near plane"},
      {"volume", "general", "triangles, silhouette or general",
       "volume geometry: every light-facing triangle, silhouette edges (closed meshes), or edge counters (any mesh)"},
      {"eye_correction", "1", "0 or 1", "zpass: start the count at the number of volumes containing the eye"},
      {"multiplicity", "repeat", "repeat or add_k",
       "a quad of multiplicity k: drawn k times (GL), or once with the stencil stage's add-k extension"},
      {"cull", "0", "0 or 1",
       "caster culling: triangles wholly in shadow (in a coarse depth map from the light, or behind their own "
       "closed mesh) make no volume (not for silhouette volumes)"},
      {"clamp", "0", "0 or 1",
       "receiver culling and clamping: volumes end just beyond the farthest visible point of their footprint; "
       "triangles with none beyond them make no volume (silhouette volumes: clamped only)"},
  };
}

namespace {

enum class Counting { ZPass, ZFail, Mixed };

struct Settings {
  Counting counting = Counting::ZFail;
  VolumeMode mode = VolumeMode::General;
  bool eyeCorrection = true;
  bool addK = false;  // multiplicity=add_k
  bool cull = false;   // caster culling against a coarse light depth map
  bool clamp = false;  // receiver culling and clamping
};

// A 0 or 1 parameter.
bool switchParameter(const ParameterSet& parameters, const std::string& name) {
  const float value = parameters.number(name);
  if (value != 0.0f && value != 1.0f) throw InputError("shadow-volume: " + name + " must be 0 or 1");
  return value == 1.0f;
}

Settings settingsFrom(const ParameterSet& parameters) {
  Settings s;
  const std::string counting = parameters.text("counting");
  if (counting != "zpass" && counting != "zfail" && counting != "mixed")
    throw InputError("shadow-volume: counting must be 'zpass', 'zfail' or 'mixed', not '" + counting + "'");
  s.counting = counting == "zpass" ? Counting::ZPass : counting == "zfail" ? Counting::ZFail : Counting::Mixed;
  s.mode = volumes::volumeModeFromName(parameters.text("volume"));
  const float eye = parameters.number("eye_correction");
  if (eye != 0.0f && eye != 1.0f) throw InputError("shadow-volume: eye_correction must be 0 or 1");
  s.eyeCorrection = eye == 1.0f;
  const std::string multiplicity = parameters.text("multiplicity");
  if (multiplicity != "repeat" && multiplicity != "add_k")
    throw InputError("shadow-volume: multiplicity must be 'repeat' or 'add_k', not '" + multiplicity + "'");
  s.addK = multiplicity == "add_k";
  s.cull = switchParameter(parameters, "cull");
  s.clamp = switchParameter(parameters, "clamp");
  return s;
}

// ---- The stencil pass's states (one table row per counting method) --------------

raster::RenderState stencilPassState(bool zfail) {
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  state.depth.writeMask = false;
  // Depth clamp turns off far clipping (the volumes reach infinity) and
  // near clipping; geometry cut only at w > 0 gets new vertices whose w
  // lost its sign to rounding, so user clip plane 0 cuts it just in front
  // of the eye (see drawVolume).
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

// The camera's near-plane rectangle in world space, grown by 1 % (the
// mixed method's test must not miss a volume that touches its edge).
std::array<glm::dvec3, 4> nearRectangle(const FrameRequest& request) {
  const Camera& camera = request.camera;
  const double halfHeight = 1.01 * double(camera.nearPlane) * std::tan(glm::radians(double(camera.fovYDegrees)) / 2.0);
  const double halfWidth = halfHeight * double(request.width) / double(request.height);
  const glm::dmat4 worldFromView = glm::inverse(glm::dmat4(camera.viewFromWorld()));
  std::array<glm::dvec3, 4> corners;
  const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (size_t i = 0; i < 4; ++i) {
    const glm::dvec4 pView(signs[i][0] * halfWidth, signs[i][1] * halfHeight, -double(camera.nearPlane), 1.0);
    corners[i] = glm::dvec3(worldFromView * pView);
  }
  return corners;
}

// One light's volumes, split by the counting each mesh uses.
struct LightVolumes {
  volumes::VolumeGeometry zpass, zfail;
  int zpassMeshes = 0, zfailMeshes = 0;
};

// Culling and clamping for one light (volume_culling.h): the caster map
// and the grid of the G-buffer's visible points, as the settings ask.
struct LightCulling {
  LightDepthMap casterMap;
  std::optional<volumes::ReceiverGrid> receivers;
  volumes::CullOptions options;
};

void prepareCulling(RenderContext& context, const FrameRequest& request, const Light& light, const Settings& s,
                    const Frame& frame, LightCulling& culling) {
  const Scene& scene = *request.scene;
  const volumes::ExtrusionLight extrusion = volumes::extrusionLightOf(light);
  const glm::dvec3 sceneMin(scene.boundsMin), sceneMax(scene.boundsMax);
  culling.options.mode = s.mode;
  culling.options.marginWorld = volumes::kMarginOfSceneSize * glm::length(sceneMax - sceneMin);
  // z-pass: meshes whose volumes hold the eye stay whole (its correction).
  if (s.counting == Counting::ZPass) culling.options.eye = glm::dvec3(request.camera.eye);
  if (s.cull) {
    volumes::renderCasterCullingMap(context, scene, light, s.mode, culling.casterMap);
    culling.options.casterMap = &culling.casterMap;
  }
  if (s.clamp) {
    culling.receivers = volumes::receiverGridOf(extrusion, frame.position, sceneMin, sceneMax);
    culling.options.receivers = &*culling.receivers;
  }
}

LightVolumes sceneVolumes(RenderContext& context, const FrameRequest& request,
                          std::span<const volumes::WeldedMesh> meshes, const Light& light, const Settings& s,
                          const Frame& frame, ShadowVolumeFill& fill) {
  LightVolumes result;
  result.zpass.repeatMultiples = result.zfail.repeatMultiples = !s.addK;
  const volumes::ExtrusionLight extrusion = volumes::extrusionLightOf(light);
  const std::array<glm::dvec3, 4> nearCorners = nearRectangle(request);
  LightCulling culling;
  if (s.cull || s.clamp) prepareCulling(context, request, light, s, frame, culling);
  for (size_t m = 0; m < meshes.size(); ++m) {
    const MeshInstance& mesh = request.scene->meshes[m];
    const bool zfail = s.counting == Counting::ZFail ||
                       (s.counting == Counting::Mixed &&
                        volumes::volumeMayReachRectangle(glm::dvec3(mesh.boundsMin), glm::dvec3(mesh.boundsMax),
                                                         extrusion, nearCorners));
    // z-pass draws the light caps too: a caster the G-buffer culls lets the
    // eye ray into its volume through its light cap (and, clamped, the
    // finite dark caps: an eye ray can leave the volume through one).
    volumes::CulledMesh culled;
    if (s.cull || s.clamp) {
      volumes::CullCounts counts;
      culled = volumes::cullAndClamp(meshes[m], extrusion, culling.options, counts);
      fill.culledInShadow += counts.inShadow;
      fill.culledNoReceiver += counts.noReceiver;
      fill.clampedVertices += counts.clampedVertices;
    }
    volumes::appendVolume(s.cull || s.clamp ? culled.mesh : meshes[m], int32_t(m), extrusion, s.mode,
                          zfail ? volumes::Caps::LightAndDark : volumes::Caps::LightAndFiniteDark,
                          zfail ? result.zfail : result.zpass, culled.reach);
    ++(zfail ? result.zfailMeshes : result.zpassMeshes);
  }
  return result;
}

// The z-pass clear: volumes containing the eye (only z-pass counts from
// the eye's side; mixed sends every volume that may reach the near plane to
// z-fail).
uint8_t stencilClearValue(std::span<const volumes::WeldedMesh> meshes, const Light& light, const Settings& s,
                          const glm::vec3& eyeWorld) {
  if (s.counting != Counting::ZPass || !s.eyeCorrection) return 0;
  const volumes::ExtrusionLight extrusion = volumes::extrusionLightOf(light);
  int count = 0;
  for (const volumes::WeldedMesh& mesh : meshes)
    count += volumes::volumesContaining(mesh, extrusion, s.mode, glm::dvec3(eyeWorld));
  return uint8_t(unsigned(count) & 0xFFu);  // the stencil counts modulo 256
}

// Draws volume triangles from the camera. Clip distance 0 keeps clip w >=
// near / 1000 (view depth): next to the eye, so that z-pass counts from
// (almost) the eye point, where its correction is computed, instead of the
// near plane (a volume face between the eye and the near plane cut the
// count over half of zdm2's screen); far enough from w = 0 that clipping's
// float rounding (about 2^-23 of the larger |w| of an edge) cannot flip w's
// sign for scenes within 8000 near distances of the eye. z-fail ignores
// what lies in front of the surface, so it does not mind either plane.
void drawVolume(raster::Rasterizer& rasterizer, raster::Framebuffer& target, const volumes::VolumeGeometry& geometry,
                std::span<const uint32_t> indices, const glm::mat4& clipFromWorld, float eyePlaneW,
                const raster::RenderState& state, raster::FragmentShader fragmentShader = {}) {
  if (indices.empty()) return;
  raster::DrawCall call;
  call.state = state;
  call.vertexCount = uint32_t(geometry.vertices.size());
  call.indices = indices;
  call.vertexShader = [&geometry, clipFromWorld, eyePlaneW](uint32_t i, raster::VertexOut& out) {
    out.clip = clipFromWorld * geometry.vertices[i];
    out.clipDistance[0] = out.clip.w - eyePlaneW;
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

// The side triangles of each multiplicity (add_k), by increasing k; a k
// that is a multiple of 256 changes no 8-bit count and is left out.
std::map<int, std::vector<uint32_t>> sidesByMultiplicity(const volumes::VolumeGeometry& g) {
  std::map<int, std::vector<uint32_t>> byStep;
  for (size_t t = 0; t < g.sideSteps.size(); ++t) {
    if (g.sideSteps[t] % 256 == 0) continue;
    std::vector<uint32_t>& indices = byStep[g.sideSteps[t]];
    indices.insert(indices.end(), g.sides.begin() + std::ptrdiff_t(3 * t), g.sides.begin() + std::ptrdiff_t(3 * t + 3));
  }
  return byStep;
}

// The per-pixel fill (FrameRequest::recordStencilFill): a shader that counts
// every covered fragment of its pixel, then runs `inner` (keep when none).
// Its draw runs the tests late, after it, so that it sees the fragments the
// tests reject too; a pixel's fragments are shaded by one thread at a time
// (a tile is one thread's, stage4_bin.h), so the counts need no atomics.
raster::FragmentShader countingFill(std::vector<uint32_t>* fill, int width, raster::FragmentShader inner) {
  if (!fill) return inner;
  return [fill, width, inner = std::move(inner)](const raster::FragmentIn& in, raster::FragmentOut& out) {
    ++(*fill)[size_t(in.y) * size_t(width) + size_t(in.x)];
    return inner ? inner(in, out) : true;
  };
}

// Runs the draws queued by `draw` and adds the fragments they covered and
// the stencil values they changed.
void measured(raster::Rasterizer& rasterizer, int64_t& covered, int64_t& stencilWrites,
              const std::function<void()>& draw) {
  const raster::RasterStats before = rasterizer.stats();
  draw();
  rasterizer.finish();
  covered += int64_t(rasterizer.stats().fragmentsCovered - before.fragmentsCovered);
  stencilWrites += int64_t(rasterizer.stats().stencilWrites - before.stencilWrites);
}

// Steps 2 and 3 for one light: the stencil of `gbuffer` holds its counts.
void countVolumes(RenderContext& context, const FrameRequest& request, std::span<const volumes::WeldedMesh> meshes,
                  const Light& light, const Settings& s, Frame& frame, raster::Framebuffer& gbuffer,
                  ShadowVolumeFill& fill) {
  raster::ClearValues clear;
  clear.clearColor = clear.clearDepth = false;
  clear.stencil = stencilClearValue(meshes, light, s, request.camera.eye);
  context.rasterizer.clear(gbuffer, clear);
  const LightVolumes volumes = sceneVolumes(context, request, meshes, light, s, frame, fill);
  fill.zpassMeshes += volumes.zpassMeshes;
  fill.zfailMeshes += volumes.zfailMeshes;
  fill.sideQuads += volumes.zpass.sideQuadCount + volumes.zfail.sideQuadCount;
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  const float eyePlaneW = 1e-3f * request.camera.nearPlane;
  raster::Rasterizer& rasterizer = context.rasterizer;
  auto each = [&](const std::function<void(const volumes::VolumeGeometry&, bool zfail)>& body) {
    body(volumes.zpass, false);
    body(volumes.zfail, true);
  };
  std::vector<uint32_t>* pixelFill = request.recordStencilFill ? &frame.stencilFill : nullptr;
  std::vector<std::vector<uint32_t>> sidesByStep;  // add_k: alive until the draws finish
  measured(rasterizer, fill.sideFragments, fill.stencilWrites, [&] {
    each([&](const volumes::VolumeGeometry& g, bool zfail) {
      if (!s.addK) {
        drawVolume(rasterizer, gbuffer, g, g.sides, clipFromWorld, eyePlaneW, stencilPassState(zfail),
                   countingFill(pixelFill, frame.width, {}));
        return;
      }
      // One draw per multiplicity k, each fragment stepping the stencil by k.
      for (auto& [k, indices] : sidesByMultiplicity(g)) {
        raster::RenderState state = stencilPassState(zfail);
        state.stencil.front.opValue = state.stencil.back.opValue = uint8_t(k & 0xFF);  // counts are modulo 256
        drawVolume(rasterizer, gbuffer, g, sidesByStep.emplace_back(std::move(indices)), clipFromWorld, eyePlaneW,
                   state, countingFill(pixelFill, frame.width, {}));
      }
    });
  });
  measured(rasterizer, fill.capFragments, fill.stencilWrites, [&] {
    each([&](const volumes::VolumeGeometry& g, bool zfail) {
      drawVolume(rasterizer, gbuffer, g, g.caps, clipFromWorld, eyePlaneW, stencilPassState(zfail),
                 countingFill(pixelFill, frame.width, capFragments(g, frame, false)));
    });
  });
  // The own-triangle draw repeats the caps' coverage: its fill is not the
  // algorithm's (one cap draw in GL) and is not counted; its writes are.
  int64_t ownCovered = 0;
  measured(rasterizer, ownCovered, fill.stencilWrites, [&] {
    each([&](const volumes::VolumeGeometry& g, bool zfail) {
      drawVolume(rasterizer, gbuffer, g, g.caps, clipFromWorld, eyePlaneW, ownCapState(zfail),
                 capFragments(g, frame, true));
    });
  });
}

}  // namespace

void ShadowVolumeTechnique::render(RenderContext& context, const FrameRequest& request,
                                   const ParameterSet& parameters, Frame& frame) const {
  renderShadowVolumes(context, request, parameters, frame);
}

ShadowVolumeFill renderShadowVolumes(RenderContext& context, const FrameRequest& request,
                                     const ParameterSet& parameters, Frame& frame) {
  const Settings s = settingsFrom(parameters);
  ShadowVolumeFill fill;
  const std::vector<DrawItem> items = makeDrawList(*request.scene);
  const std::vector<volumes::WeldedMesh> meshes = weldScene(*request.scene);

  // Pass 1: the camera's G-buffer, whose depth the stencil passes test against.
  raster::Framebuffer& gbuffer = drawCameraGBuffer(context, request, items, frame);
  const size_t lightCount = request.lights.size();
  const int width = frame.width;

  if (request.recordStencilFill) frame.stencilFill.assign(size_t(width) * size_t(frame.height), 0);
  for (size_t l = 0; l < lightCount; ++l) {
    // Passes 2 and 3: clear and count.
    countVolumes(context, request, meshes, request.lights[l], s, frame, gbuffer, fill);
    // Pass 4: lit where the count is zero (each row writes its own pixels).
    const std::vector<uint8_t>& stencil = gbuffer.stencil();
    context.rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        frame.visibility[p * lightCount + l] = stencil[p] == 0 ? 1.0f : 0.0f;
      }
    });
    if (int(l) == request.stencilLight) frame.stencil = stencil;
  }
  shadeLambert(context.rasterizer, gbuffer, request.lights, frame);
  drawCameraBlendedSurfaces(context, request, items, gbuffer, frame);
  return fill;
}

}  // namespace sl
