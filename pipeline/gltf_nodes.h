// Internal to the glTF loader: the node hierarchy (glTF 2.0 §3.5).
//
// The hierarchy MUST be a set of disjoint strict trees (§3.5.2); files that
// break this are refused rather than drawn twice or looped over. Nothing here
// recurses: the graph is checked by walking parent links and traversed with
// an explicit stack, so a hostile file cannot exhaust the call stack.
#pragma once

#include <tiny_gltf.h>

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace sl::gltf {

/// A node of the displayed scene with its global transform (§3.5.3).
struct PlacedNode {
  int index = -1;
  glm::dmat4 worldFromNode{1.0};
};

/// The node's local transform: `matrix`, or T * R * S (§3.5.3). Throws
/// FormatError on wrong array lengths or non-finite values.
glm::dmat4 localTransform(const tinygltf::Node& node, int index);

/// Checks the whole node graph (child indices, one parent at most, no cycle,
/// depth <= limits::kMaxNodeDepth), picks the scene to display (`scene`, else
/// scene 0, else every root node) and returns its nodes parent-first with
/// their global transforms. Throws FormatError; notes go to `log`.
std::vector<PlacedNode> placeSceneNodes(const tinygltf::Model& model, std::vector<std::string>& log);

}  // namespace sl::gltf
