#include "techniques/reflections/environment_map.h"

#include "techniques/reflections/environment_probe.h"

namespace sl {

std::vector<TechniqueParameter> EnvironmentMapTechnique::parameters() const { return environmentProbeParameters(); }

void EnvironmentMapTechnique::prepareScene(Scene& scene, const ParameterSet& parameters) const {
  const Technique& shadows = shadowTechniqueParameter(parameters, name());
  shadows.prepareScene(scene, shadows.parse());
}

void EnvironmentMapTechnique::render(RenderContext& context, const FrameRequest& request,
                                     const ParameterSet& parameters, Frame& frame) const {
  const EnvironmentProbe probe = environmentProbeFrom(*request.scene, request.camera.eye, parameters, name());
  // An environment at infinity: the reflected direction is all that counts.
  renderEnvironmentReflection(
      context, request, probe, [](const glm::vec3&, const glm::vec3& reflectedWorld) { return reflectedWorld; },
      frame);
}

}  // namespace sl
