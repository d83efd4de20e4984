#include "techniques/reflections/environment_map.h"

namespace sl {

EnvironmentLookup EnvironmentMapTechnique::lookupFor(const FrameRequest&, const ParameterSet&,
                                                     const EnvironmentProbe&) const {
  // An environment at infinity: the reflected direction is all that counts.
  return [](const glm::vec3&, const glm::vec3& reflectedWorld) { return reflectedWorld; };
}

}  // namespace sl
