#include "tools/peer/shadowlab_side.h"

namespace sl::peer {

namespace {

// The camera workload's varyings: world position, shading normal, light clip position.
constexpr int kVaryingWorld = 0, kVaryingNormal = 3, kVaryingLightClip = 6, kVaryingCount = 10;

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

// The light-clip position as a continuous point of the map (x right, y
// down, texel centres at +0.5) with the receiver bias: what the GLSL shader
// computes as (s, t, ref) with t = 1 - y / size.
MapPoint biasedMapPoint(const glm::vec4& pLightClip, int size) {
  MapPoint point = windowPoint(pLightClip, size);
  point.depth -= kReceiverBias;
  return point;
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
  rasterizer_.clear(mapTarget_, {});
  drawDepthOnly(rasterizer_, mapTarget_, in_.items, in_.lightView.clipFromWorld, depthPassState());
}

void ShadowlabSide::prepareCamera() {
  map_.size = kMapSize;
  map_.view = in_.lightView;
  map_.depth = mapTarget_.depth();
  map_.caster.clear();
}

void ShadowlabSide::runCamera() {
  rasterizer_.clear(cameraTarget_, {});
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
    call.fragmentShader = [this, lightVector](const raster::FragmentIn& fragment, raster::FragmentOut& out) {
      const float* v = fragment.varyings;
      const glm::vec3 pWorld(v[kVaryingWorld], v[kVaryingWorld + 1], v[kVaryingWorld + 2]);
      const glm::vec3 normal(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
      const glm::vec4 pLightClip(v[kVaryingLightClip], v[kVaryingLightClip + 1], v[kVaryingLightClip + 2],
                                 v[kVaryingLightClip + 3]);
      const float lit = pcfSample(map_, biasedMapPoint(pLightClip, map_.size), oneTap_).visibility;
      const float lambert = toLightLambert(lightVector, pWorld, normal);
      out.color[0] = glm::vec4(lambert * lit, lambert, lit, 1.0f);
      return true;
    };
    rasterizer_.draw(cameraTarget_, std::move(call));
  }
  rasterizer_.finish();
}

void ShadowlabSide::prepareStencil() {
  rasterizer_.clear(stencilTarget_, {});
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
  rasterizer_.clear(stencilTarget_, clear);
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
