// Internal to the glTF loader: materials, cameras and lights.
#pragma once

#include "pipeline/gltf_images.h"
#include "pipeline/gltf_nodes.h"
#include "pipeline/scene.h"

#include <tiny_gltf.h>

#include <optional>
#include <string>
#include <vector>

namespace sl::gltf {

/// glTF 2.0 §3.9 materials, one per glTF material in order. Base-colour
/// images are decoded into `textures` (once each) and referenced by index.
/// Throws FormatError; notes (ignored extensions, texture sets) go to `log`.
std::vector<Material> convertMaterials(const tinygltf::Model& model, const DeferredImages& images,
                                       std::vector<Texture>& textures, std::vector<std::string>& log);

/// The perspective camera on this node, placed by its global transform
/// (§3.10.2: looks down local -Z, up is local +Y, scale ignored). nullopt
/// when the node has none, or an orthographic one (logged).
std::optional<Camera> cameraOf(const tinygltf::Model& model, const PlacedNode& node, std::vector<std::string>& log);

/// The KHR_lights_punctual light on this node: lights shine down local -Z.
std::optional<Light> lightOf(const tinygltf::Model& model, const PlacedNode& node, std::vector<std::string>& log);

}  // namespace sl::gltf
