#include "techniques/technique.h"

#include <charconv>
#include <cmath>

#include "pipeline/errors.h"
#include "techniques/cascaded_shadow_map.h"
#include "techniques/cube_shadow_map.h"
#include "techniques/dual_depth_shadow_map.h"
#include "techniques/midpoint_shadow_map.h"
#include "techniques/pcf.h"
#include "techniques/planar_shadow.h"
#include "techniques/raytraced_shadow.h"
#include "techniques/reflections/environment_map.h"
#include "techniques/reflections/parallax_cube_map.h"
#include "techniques/reflections/planar_reflection.h"
#include "techniques/second_depth_shadow_map.h"
#include "techniques/shadow_map.h"
#include "techniques/shadow_volumes/shadow_volume.h"
#include "techniques/unshadowed.h"

namespace sl {

ParameterSet::ParameterSet(const std::vector<std::string>& assignments,
                           const std::vector<TechniqueParameter>& declared, std::string_view techniqueName)
    : technique_(techniqueName) {
  for (const TechniqueParameter& p : declared) {
    if (!p.defaultValue.empty()) values_[p.name] = p.defaultValue;
  }
  for (const std::string& item : assignments) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set '" + item + "' is not of the form KEY=VALUE");
    }
    const std::string key = item.substr(0, eq);
    bool known = false;
    for (const TechniqueParameter& p : declared) known |= p.name == key;
    if (!known) {
      throw InputError("technique '" + technique_ + "' has no parameter '" + key +
                       "' (see 'shadowlab techniques')");
    }
    values_[key] = item.substr(eq + 1);
  }
}

bool ParameterSet::isSet(std::string_view name) const { return values_.find(name) != values_.end(); }

std::string ParameterSet::text(std::string_view name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::string() : it->second;
}

float ParameterSet::number(std::string_view name) const {
  if (!isSet(name)) {
    throw InputError("parameter '" + std::string(name) + "' of technique '" + technique_ + "' is not set");
  }
  const std::string value = text(name);
  float result = 0.0f;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), result);
  if (error != std::errc() || end != value.data() + value.size() || !std::isfinite(result)) {
    throw InputError("parameter '" + std::string(name) + "' of technique '" + technique_ + "' is not a number: '" +
                     value + "'");
  }
  return result;
}

const std::vector<std::unique_ptr<Technique>>& techniqueRegistry() {
  static const std::vector<std::unique_ptr<Technique>> registry = [] {
    std::vector<std::unique_ptr<Technique>> all;
    all.push_back(std::make_unique<UnshadowedTechnique>());
    all.push_back(std::make_unique<PlanarShadowTechnique>());
    all.push_back(std::make_unique<ShadowMapTechnique>());
    all.push_back(std::make_unique<MidpointShadowMapTechnique>());
    all.push_back(std::make_unique<SecondDepthShadowMapTechnique>());
    all.push_back(std::make_unique<DualDepthShadowMapTechnique>());
    all.push_back(std::make_unique<PcfTechnique>());
    all.push_back(std::make_unique<CubeShadowMapTechnique>());
    all.push_back(std::make_unique<CascadedShadowMapTechnique>());
    all.push_back(std::make_unique<ShadowVolumeTechnique>());
    all.push_back(std::make_unique<RaytracedShadowTechnique>());
    all.push_back(std::make_unique<PlanarReflectionTechnique>());
    all.push_back(std::make_unique<EnvironmentMapTechnique>());
    all.push_back(std::make_unique<ParallaxCubeMapTechnique>());
    return all;
  }();
  return registry;
}

const Technique* findTechnique(std::string_view name) {
  for (const auto& technique : techniqueRegistry()) {
    if (technique->name() == name) return technique.get();
  }
  return nullptr;
}

}  // namespace sl
