#include "tools/peer/peer_inputs.h"

#include <algorithm>

#include "techniques/unshadowed.h"

namespace sl::peer {

std::unique_ptr<Inputs> makeInputs(const cli::ViewFlags& view) {
  auto in = std::make_unique<Inputs>();
  in->scene = cli::loadScene(view);
  in->request = cli::makeRequest(in->scene, view);
  if (in->request.lights.empty()) throw cli::UsageError("the scene has no light");
  in->light = in->request.lights.front();

  // The meshes a depth pass draws: opaque and masked ones (a mask is drawn
  // whole on both sides: no texture is sampled).
  for (DrawItem& item : makeDrawList(in->scene))
    if (item.material->alphaMode != Material::AlphaMode::Blend) in->items.push_back(std::move(item));

  in->lightView = fitLightView(in->scene, in->light, kMapSize);
  in->cameraClipFromWorld = cameraClipFromWorld(in->request);
  in->lightVector = in->light.type == Light::Type::Directional ? glm::vec4(-in->light.direction, 0.0f)
                                                               : glm::vec4(in->light.position, 1.0f);

  // The volumes: every drawn mesh welded, silhouette quads and both caps.
  const volumes::ExtrusionLight extrusion = volumes::extrusionLightOf(in->light);
  for (const DrawItem& item : in->items) {
    const volumes::WeldedMesh welded = volumes::weldMesh(item.mesh->positions, item.mesh->indices);
    volumes::appendVolume(welded, item.meshId, extrusion, volumes::VolumeMode::Silhouette,
                          volumes::Caps::LightAndDark, in->volumes);
  }
  in->eyePlaneW = 1e-3f * in->request.camera.nearPlane;
  return in;
}

raster::RenderState depthPassState() {
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  return state;
}

raster::RenderState stencilPassState() {
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  state.depth.writeMask = false;
  state.depth.clamp = true;       // the volumes reach infinity: no near/far clipping
  state.clipDistanceEnabled = 1;  // ... but cut just in front of the eye (clip w >= eyePlaneW)
  state.colorMask = {false, false, false, false};
  state.stencil.enabled = true;   // no culling: front faces enter a volume, back faces leave it
  state.stencil.front.depthFail = raster::StencilOp::DecrWrap;
  state.stencil.back.depthFail = raster::StencilOp::IncrWrap;
  return state;
}


}  // namespace sl::peer
