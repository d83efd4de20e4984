#include "tools/peer/shadowlab_side.h"

#include "raster/simd_dispatch.h"

namespace sl::peer {

namespace {

// The camera workload's varyings: world position, shading normal, light clip position.
constexpr int kVaryingWorld = 0, kVaryingNormal = 3, kVaryingLightClip = 6, kVaryingCount = 10;
constexpr int kMaxTileSize = raster::kMaxTileSize;

Planes planesOf(const raster::Framebuffer& target) {
  Planes planes;
  planes.width = target.width();
  planes.height = target.height();
  if (target.hasDepth()) planes.depth = target.depth();
  if (target.hasStencil()) planes.stencil = target.stencil();
  if (target.colorTargetCount() > 0) {
    planes.shade.reserve(target.color(0).size());
    for (const glm::vec4& c : target.color(0)) planes.shade.push_back(c.r);
  }
  return planes;
}

// The camera pass's fragment shader over a run: Lambert times one GL LINEAR
// depth comparison, as kCameraFragment in gl_peer.cpp. Each step is a loop
// over the run, so that the compiler vectorises it; the loops take their
// arrays as restrict-qualified parameters, without which the compiler will
// not vectorise them (it would need more run-time alias checks than it
// allows).

// The light-clip positions as continuous points of the map (x right, y
// down, texel centres at +0.5) with the receiver bias: what the GLSL shader
// computes as (s, t, ref) with t = 1 - y / size.
SL_SIMD_CLONES
void biasedMapPoints(int count, int size, const float* __restrict clipX, const float* __restrict clipY,
                     const float* __restrict clipZ, const float* __restrict clipW, float* __restrict mapX,
                     float* __restrict mapY, float* __restrict mapDepth) {
  for (int k = 0; k < count; ++k) {
    const MapPoint point = windowPoint(glm::vec4(clipX[k], clipY[k], clipZ[k], clipW[k]), size);
    mapX[k] = point.x;
    mapY[k] = point.y;
    mapDepth[k] = point.depth - kReceiverBias;
  }
}

// Lambert * lit at each fragment of the run, into its color.
SL_SIMD_CLONES
void litLambert(int count, const glm::vec4& lightVector, const float* __restrict worldX,
                const float* __restrict worldY, const float* __restrict worldZ, const float* __restrict normalX,
                const float* __restrict normalY, const float* __restrict normalZ, const float* __restrict lit,
                glm::vec4* __restrict color) {
  for (int k = 0; k < count; ++k) {
    const float lambert = toLightLambert(lightVector, glm::vec3(worldX[k], worldY[k], worldZ[k]),
                                         glm::vec3(normalX[k], normalY[k], normalZ[k]));
    color[k] = glm::vec4(lambert * lit[k], lambert, lit[k], 1.0f);
  }
}

void shadeCameraRun(const LightDepthMap& map, const PcfFilter& oneTap, const glm::vec4& lightVector,
                    const raster::FragmentRun& run, glm::vec4* color) {
  float mapX[kMaxTileSize], mapY[kMaxTileSize], mapDepth[kMaxTileSize], lit[kMaxTileSize];
  biasedMapPoints(run.count, map.size, run.varying(kVaryingLightClip), run.varying(kVaryingLightClip + 1),
                  run.varying(kVaryingLightClip + 2), run.varying(kVaryingLightClip + 3), mapX, mapY, mapDepth);
  pcfVisibilityRun(map, oneTap, run.count, mapX, mapY, mapDepth, lit);
  litLambert(run.count, lightVector, run.varying(kVaryingWorld), run.varying(kVaryingWorld + 1),
             run.varying(kVaryingWorld + 2), run.varying(kVaryingNormal), run.varying(kVaryingNormal + 1),
             run.varying(kVaryingNormal + 2), lit, color);
}

}  // namespace

ShadowlabSide::ShadowlabSide(const Inputs& inputs, int threads)
    : in_(inputs),
      rasterizer_(raster::RasterConfig{threads, raster::kDefaultTileSize}),
      mapTarget_({kMapSize, kMapSize, 0, true, false}),
      cameraTarget_({inputs.request.width, inputs.request.height, 1, true, false}),
      stencilTarget_({inputs.request.width, inputs.request.height, 0, true, true}) {
  oneTap_.kernel = 1;
  oneTap_.taps = PcfFilter::Taps::Grid;
  oneTap_.offsetsTexels = {glm::vec2(0.0f)};
}

void ShadowlabSide::runDepth() {
  rasterizer_.queueClear(mapTarget_, {});
  drawDepthOnly(rasterizer_, mapTarget_, in_.items, in_.lightView.clipFromWorld, depthPassState());
}

void ShadowlabSide::prepareCamera() {
  map_.size = kMapSize;
  map_.view = in_.lightView;
  map_.depth = mapTarget_.depth();
  map_.caster.clear();
}

void ShadowlabSide::runCamera() {
  rasterizer_.queueClear(cameraTarget_, {});
  const glm::mat4 cameraClipFromWorld = in_.cameraClipFromWorld, lightClipFromWorld = in_.lightView.clipFromWorld;
  const glm::vec4 lightVector = in_.lightVector;
  for (const DrawItem& item : in_.items) {
    const MeshInstance& mesh = *item.mesh;
    raster::DrawCall call;
    call.state = opaqueSurfaceState(*item.material);
    call.vertexCount = uint32_t(mesh.positions.size());
    call.indices = mesh.indices;
    call.varyingCount = kVaryingCount;
    call.vertexShader = [&mesh, cameraClipFromWorld, lightClipFromWorld](uint32_t i, raster::VertexOut& out) {
      const glm::vec4 pWorld(mesh.positions[i], 1.0f);
      out.clip = cameraClipFromWorld * pWorld;
      const glm::vec4 pLightClip = lightClipFromWorld * pWorld;
      for (int k = 0; k < 3; ++k) {
        out.varyings[kVaryingWorld + k] = pWorld[k];
        out.varyings[kVaryingNormal + k] = mesh.normals[i][k];
      }
      for (int k = 0; k < 4; ++k) out.varyings[kVaryingLightClip + k] = pLightClip[k];
    };
    call.runShader = [this, lightVector](const raster::FragmentRun& run, raster::FragmentRunOut& out) {
      shadeCameraRun(map_, oneTap_, lightVector, run, out.color[0]);
    };
    rasterizer_.draw(cameraTarget_, std::move(call));
  }
  rasterizer_.finish();
}

void ShadowlabSide::prepareStencil() {
  rasterizer_.queueClear(stencilTarget_, {});
  const glm::mat4 clipFromWorld = in_.cameraClipFromWorld;
  for (const DrawItem& item : in_.items) {
    const MeshInstance& mesh = *item.mesh;
    raster::DrawCall call;
    call.state = opaqueSurfaceState(*item.material);
    call.vertexCount = uint32_t(mesh.positions.size());
    call.indices = mesh.indices;
    call.vertexShader = [&mesh, clipFromWorld](uint32_t i, raster::VertexOut& out) {
      out.clip = clipFromWorld * glm::vec4(mesh.positions[i], 1.0f);
      out.clip.z -= kPrepassNudgeNdc * out.clip.w;
    };
    rasterizer_.draw(stencilTarget_, std::move(call));
  }
  rasterizer_.finish();
}

void ShadowlabSide::runStencil() {
  raster::ClearValues clear;
  clear.clearColor = clear.clearDepth = false;
  rasterizer_.queueClear(stencilTarget_, clear);
  const volumes::VolumeGeometry& geometry = in_.volumes;
  const glm::mat4 clipFromWorld = in_.cameraClipFromWorld;
  const float eyePlaneW = in_.eyePlaneW;
  for (const std::vector<uint32_t>* indices : {&geometry.sides, &geometry.caps}) {
    if (indices->empty()) continue;
    raster::DrawCall call;
    call.state = stencilPassState();
    call.vertexCount = uint32_t(geometry.vertices.size());
    call.indices = *indices;
    call.vertexShader = [&geometry, clipFromWorld, eyePlaneW](uint32_t i, raster::VertexOut& out) {
      out.clip = clipFromWorld * geometry.vertices[i];
      out.clipDistance[0] = out.clip.w - eyePlaneW;
    };
    rasterizer_.draw(stencilTarget_, std::move(call));
  }
  rasterizer_.finish();
}

Planes ShadowlabSide::depthPlanes() const { return planesOf(mapTarget_); }
Planes ShadowlabSide::cameraPlanes() const { return planesOf(cameraTarget_); }
Planes ShadowlabSide::stencilPlanes() const { return planesOf(stencilTarget_); }

}  // namespace sl::peer
