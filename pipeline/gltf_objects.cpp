#include "pipeline/gltf_objects.h"

#include "pipeline/gltf_common.h"

#include <glm/gtc/constants.hpp>

#include <cmath>
#include <map>
#include <set>

namespace sl::gltf {

namespace {

bool finite(double v) { return std::isfinite(v); }

// ---- Materials (§3.9) --------------------------------------------------------

Material::AlphaMode alphaModeOf(const std::string& mode, int index) {
  if (mode == "OPAQUE" || mode.empty()) return Material::AlphaMode::Opaque;
  if (mode == "MASK") return Material::AlphaMode::Mask;
  if (mode == "BLEND") return Material::AlphaMode::Blend;
  fail("material {} has unknown alphaMode '{}'", index, mode);
}

glm::vec4 baseColorFactorOf(const std::vector<double>& factor, int index) {
  if (factor.size() != 4) fail("material {} baseColorFactor has {} numbers, not 4", index, factor.size());
  for (double v : factor)
    if (!finite(v)) fail("material {} baseColorFactor is not finite", index);
  return {float(factor[0]), float(factor[1]), float(factor[2]), float(factor[3])};
}

// Shared state while converting: decoded images and what to tell the user.
struct TextureCache {
  const tinygltf::Model& model;
  const DeferredImages& images;
  std::vector<Texture>& textures;
  std::map<int, int> textureOfImage;
  bool notedWrap = false;
};

// Index into Scene::textures of a base-colour TextureInfo, or -1 when it
// cannot be used (logged).
int baseColorTextureOf(const tinygltf::TextureInfo& info, int materialIndex, TextureCache& cache,
                       std::vector<std::string>& log) {
  if (info.index < 0) return -1;
  const tinygltf::Texture& texture = at(cache.model.textures, info.index, "texture");
  if (texture.source < 0) {
    log.push_back(
        fmt::format("material {}: base colour texture {} has no core image source "
                    "(extension images are not supported); using the factor only",
                    materialIndex, info.index));
    return -1;
  }
  if (info.texCoord != 0) {
    log.push_back(
        fmt::format("material {}: base colour uses TEXCOORD_{}, only TEXCOORD_0 is read; using the factor only",
                    materialIndex, info.texCoord));
    return -1;
  }
  if (texture.sampler >= 0) {
    const tinygltf::Sampler& sampler = at(cache.model.samplers, texture.sampler, "sampler");
    const bool repeat = sampler.wrapS == TINYGLTF_TEXTURE_WRAP_REPEAT && sampler.wrapT == TINYGLTF_TEXTURE_WRAP_REPEAT;
    if (!repeat && !cache.notedWrap) log.push_back("texture wrap modes other than REPEAT are sampled as REPEAT");
    cache.notedWrap = cache.notedWrap || !repeat;
  }

  // Decode each image once, however many materials use it.
  auto [it, inserted] = cache.textureOfImage.try_emplace(texture.source, int(cache.textures.size()));
  if (inserted) cache.textures.push_back(decodeBaseColorImage(cache.model, texture.source, cache.images));
  return it->second;
}

// ---- Placement from a node (§3.10.2) -------------------------------------------

struct Pose {
  glm::vec3 position;
  glm::vec3 forward;  // local -Z
  glm::vec3 up;       // local +Y
};

std::optional<Pose> poseOf(const PlacedNode& node) {
  const glm::dmat4& m = node.worldFromNode;
  const glm::dvec3 position(m[3]);
  const glm::dvec3 forward = glm::dmat3(m) * glm::dvec3(0.0, 0.0, -1.0);
  const glm::dvec3 up = glm::dmat3(m) * glm::dvec3(0.0, 1.0, 0.0);
  const double fl = glm::length(forward), ul = glm::length(up);
  if (!(fl > 0.0) || !(ul > 0.0) || !finite(fl) || !finite(ul)) return std::nullopt;
  return Pose{glm::vec3(position), glm::vec3(forward / fl), glm::vec3(up / ul)};
}

int lightIndexOf(const tinygltf::Node& node) {
  auto it = node.extensions.find("KHR_lights_punctual");
  if (it == node.extensions.end() || !it->second.IsObject() || !it->second.Has("light")) return -1;
  const tinygltf::Value& light = it->second.Get("light");
  if (!light.IsNumber()) fail("KHR_lights_punctual light reference is not a number");
  return light.GetNumberAsInt();
}

}  // namespace

std::vector<Material> convertMaterials(const tinygltf::Model& model, const DeferredImages& images,
                                       std::vector<Texture>& textures, std::vector<std::string>& log) {
  TextureCache cache{model, images, textures, {}};
  std::set<std::string> ignoredExtensions;
  std::vector<Material> materials;
  for (size_t i = 0; i < model.materials.size(); ++i) {
    const tinygltf::Material& in = model.materials[i];
    const auto& pbr = in.pbrMetallicRoughness;
    Material out;
    out.name = in.name.empty() ? "material" + std::to_string(i) : in.name;
    out.baseColorFactor = baseColorFactorOf(pbr.baseColorFactor, int(i));
    out.baseColorTexture = baseColorTextureOf(pbr.baseColorTexture, int(i), cache, log);
    out.alphaMode = alphaModeOf(in.alphaMode, int(i));
    out.alphaCutoff = float(in.alphaCutoff);
    out.doubleSided = in.doubleSided;
    out.metallicFactor = float(pbr.metallicFactor);
    out.roughnessFactor = float(pbr.roughnessFactor);
    if (!finite(in.alphaCutoff) || in.alphaCutoff < 0.0 || !finite(pbr.metallicFactor) || !finite(pbr.roughnessFactor))
      fail("material {} has a non-finite or negative factor", i);
    for (const auto& [name, value] : in.extensions) ignoredExtensions.insert(name);
    materials.push_back(out);
  }
  if (!ignoredExtensions.empty()) {
    std::string names;
    for (const std::string& name : ignoredExtensions) names += (names.empty() ? "" : ", ") + name;
    log.push_back("material extensions ignored: " + names);
  }
  return materials;
}

std::optional<Camera> cameraOf(const tinygltf::Model& model, const PlacedNode& node, std::vector<std::string>& log) {
  const tinygltf::Node& gltfNode = model.nodes[size_t(node.index)];
  if (gltfNode.camera < 0) return std::nullopt;
  const tinygltf::Camera& camera = at(model.cameras, gltfNode.camera, "camera");
  const std::string name = !camera.name.empty()     ? camera.name
                           : !gltfNode.name.empty() ? gltfNode.name
                                                    : "camera" + std::to_string(gltfNode.camera);
  if (camera.type != "perspective") {
    log.push_back(fmt::format("camera '{}' is {}: only perspective cameras are used, skipped", name, camera.type));
    return std::nullopt;
  }

  // Projection (§3.10.3): zfar absent (0 in tinygltf) means infinite.
  const tinygltf::PerspectiveCamera& p = camera.perspective;
  if (!finite(p.yfov) || p.yfov <= 0.0 || p.yfov >= glm::pi<double>())
    fail("camera {} yfov {} is not in (0, pi)", gltfNode.camera, p.yfov);
  if (!finite(p.znear) || p.znear <= 0.0) fail("camera {} znear {} is not positive", gltfNode.camera, p.znear);
  if (p.zfar != 0.0 && (!finite(p.zfar) || p.zfar <= p.znear))
    fail("camera {} zfar {} is not beyond znear {}", gltfNode.camera, p.zfar, p.znear);

  const std::optional<Pose> pose = poseOf(node);
  if (!pose) {
    log.push_back(fmt::format("camera '{}' has a degenerate node transform, skipped", name));
    return std::nullopt;
  }
  Camera out;
  out.eye = pose->position;
  out.target = pose->position + pose->forward;
  out.up = pose->up;
  out.fovYDegrees = float(glm::degrees(p.yfov));
  out.nearPlane = float(p.znear);
  out.farPlane = p.zfar == 0.0 ? std::numeric_limits<float>::infinity() : float(p.zfar);
  out.source = "gltf:" + name;
  return out;
}

std::optional<Light> lightOf(const tinygltf::Model& model, const PlacedNode& node, std::vector<std::string>& log) {
  const int index = lightIndexOf(model.nodes[size_t(node.index)]);
  if (index < 0) return std::nullopt;
  const tinygltf::Light& light = at(model.lights, index, "KHR_lights_punctual light");

  Light out;
  out.name = light.name.empty() ? "light" + std::to_string(index) : light.name;
  if (light.type == "point")
    out.type = Light::Type::Point;
  else if (light.type == "spot")
    out.type = Light::Type::Spot;
  else if (light.type == "directional")
    out.type = Light::Type::Directional;
  else {
    log.push_back(fmt::format("light '{}' has unknown type '{}', skipped", out.name, light.type));
    return std::nullopt;
  }

  // Properties and their defaults (KHR_lights_punctual README).
  if (!light.color.empty()) {
    if (light.color.size() != 3) fail("light {} color has {} numbers, not 3", index, light.color.size());
    out.color = glm::vec3(float(light.color[0]), float(light.color[1]), float(light.color[2]));
  }
  out.intensity = float(light.intensity);
  if (light.range != 0.0) out.range = float(light.range);  // tinygltf: 0 = undefined = infinite
  const double inner = light.spot.innerConeAngle, outer = light.spot.outerConeAngle;
  if (!finite(out.color.x + out.color.y + out.color.z) || out.color.x < 0 || out.color.y < 0 || out.color.z < 0 ||
      !finite(light.intensity) || light.intensity < 0.0 || !(out.range > 0.0))
    fail("light {} has a negative or non-finite color, intensity or range", index);
  if (out.type == Light::Type::Spot) {
    if (!(inner >= 0.0 && inner < outer && outer <= glm::half_pi<double>()))
      fail("light {} cone angles inner {} and outer {} are not 0 <= inner < outer <= pi/2", index, inner, outer);
    out.innerConeAngle = float(inner);
    out.outerConeAngle = float(outer);
  }

  const std::optional<Pose> pose = poseOf(node);
  if (!pose) {
    log.push_back(fmt::format("light '{}' has a degenerate node transform, skipped", out.name));
    return std::nullopt;
  }
  out.position = pose->position;
  out.direction = pose->forward;
  return out;
}

}  // namespace sl::gltf
