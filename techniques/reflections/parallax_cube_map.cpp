#include "techniques/reflections/parallax_cube_map.h"

#include <algorithm>
#include <limits>

#include "pipeline/errors.h"
#include "techniques/reflections/environment_probe.h"

namespace sl {

std::vector<TechniqueParameter> ParallaxCubeMapTechnique::parameters() const {
  std::vector<TechniqueParameter> all = environmentProbeParameters();
  all.push_back({"box", "", "minx,miny,minz,maxx,maxy,maxz world units",
                 "the box proxy of the room that reflected rays are intersected with; default the scene's bounds"});
  return all;
}

glm::vec3 parallaxCorrectedDirection(const glm::vec3& pWorld, const glm::vec3& reflectedWorld,
                                     const glm::vec3& probeWorld, const glm::vec3& boxMin, const glm::vec3& boxMax) {
  // Inside the box, with a tolerance for points on its faces.
  const float tolerance = 1e-4f * glm::length(boxMax - boxMin);
  if (glm::any(glm::lessThan(pWorld, boxMin - tolerance)) || glm::any(glm::greaterThan(pWorld, boxMax + tolerance)))
    return reflectedWorld;
  // Where the ray leaves the box: the nearest far slab (an axis the ray
  // runs parallel to never bounds it).
  float tExit = std::numeric_limits<float>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const float d = reflectedWorld[axis];
    if (d > 0.0f) tExit = std::min(tExit, (boxMax[axis] - pWorld[axis]) / d);
    if (d < 0.0f) tExit = std::min(tExit, (boxMin[axis] - pWorld[axis]) / d);
  }
  if (!(tExit > 0.0f) || tExit == std::numeric_limits<float>::infinity()) return reflectedWorld;
  const glm::vec3 fromProbe = pWorld + tExit * reflectedWorld - probeWorld;
  return glm::dot(fromProbe, fromProbe) > 0.0f ? fromProbe : reflectedWorld;
}

EnvironmentLookup ParallaxCubeMapTechnique::lookupFor(const FrameRequest& request, const ParameterSet& parameters,
                                                      const EnvironmentProbe& probe) const {
  glm::vec3 boxMin = request.scene->boundsMin, boxMax = request.scene->boundsMax;
  if (!parameters.text("box").empty()) {
    const std::vector<float> box = numberListParameter(parameters, "box", 6, name());
    boxMin = {box[0], box[1], box[2]};
    boxMax = {box[3], box[4], box[5]};
    if (glm::any(glm::greaterThanEqual(boxMin, boxMax))) {
      throw InputError(std::string(name()) + ": box must have min < max on every axis, not '" +
                       parameters.text("box") + "'");
    }
  }
  return [probeWorld = probe.probeWorld, boxMin, boxMax](const glm::vec3& pWorld, const glm::vec3& reflectedWorld) {
    return parallaxCorrectedDirection(pWorld, reflectedWorld, probeWorld, boxMin, boxMax);
  };
}

}  // namespace sl
