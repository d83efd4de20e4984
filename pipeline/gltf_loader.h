// Loading a glTF 2.0 scene (.gltf or .glb) into a plain-data sl::Scene.
//
// The file is untrusted input. What is checked, and where:
//   - sizes (0 bytes, > 1 GiB) before parsing: gltf_loader.cpp
//   - URIs of buffers and images, no shell expansion: gltf_fs.h
//   - every accessor, bufferView and index before it is read: gltf_accessor.h
//   - the node graph (cycles, depth, two parents), without recursion: gltf_nodes.h
//   - images (format, 64 Mi pixels) before decoding: gltf_images.h
//   - extensionsRequired: only KHR_lights_punctual and KHR_materials_* (the
//     latter are ignored) are accepted; anything else is refused by name.
// Every failure is an sl::InputError whose one-line message names the file.
#pragma once

#include "pipeline/scene.h"

#include <filesystem>

namespace sl {

/// The displayed scene of the file (glTF `scene`, else scene 0, else all
/// root nodes) in world space; see scene.h for what each part holds.
/// Cameras and lights are only those in the file: call
/// addDefaultViewAndLights() (scene_defaults.h) to fill in missing ones.
/// Throws InputError, including when nothing is left to draw.
Scene loadGltf(const std::filesystem::path& file);

}  // namespace sl
