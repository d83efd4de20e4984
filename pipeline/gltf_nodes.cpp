#include "pipeline/gltf_nodes.h"

#include "pipeline/gltf_common.h"
#include "pipeline/limits.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace sl::gltf {

namespace {

bool allFinite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// parent[i] for every node, -1 for roots. Refuses bad child indices and a
// node with two parents, which would be drawn twice (§3.5.2).
std::vector<int> parentsOf(const std::vector<tinygltf::Node>& nodes) {
  std::vector<int> parent(nodes.size(), -1);
  for (size_t p = 0; p < nodes.size(); ++p) {
    for (int child : nodes[p].children) {
      at(nodes, child, "node");
      if (size_t(child) == p) fail("node graph has a cycle at node {} (its own child)", p);
      if (parent[size_t(child)] != -1)
        fail("node {} is a child of both node {} and node {}", child, parent[size_t(child)], p);
      parent[size_t(child)] = int(p);
    }
  }
  return parent;
}

// Walks up from every node. With one parent per node, a walk that meets a
// node already on its own path has found a cycle; depths are memoised so the
// whole check is linear in the node count.
void checkAcyclicAndShallow(const std::vector<int>& parent) {
  constexpr int kUnknown = -1, kOnPath = -2;
  std::vector<int> depth(parent.size(), kUnknown);
  std::vector<int> path;
  for (size_t start = 0; start < parent.size(); ++start) {
    path.clear();
    int node = int(start);
    while (node != -1 && depth[size_t(node)] == kUnknown) {
      depth[size_t(node)] = kOnPath;
      path.push_back(node);
      node = parent[size_t(node)];
    }
    if (node != -1 && depth[size_t(node)] == kOnPath) fail("node graph has a cycle at node {}", node);

    // Assign depths from the top of the walk down.
    int d = node == -1 ? -1 : depth[size_t(node)];
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      depth[size_t(*it)] = ++d;
      if (d > limits::kMaxNodeDepth) fail("node graph is deeper than {} levels at node {}", limits::kMaxNodeDepth, *it);
    }
  }
}

// The root nodes to draw (§3.5.1).
std::vector<int> sceneRoots(const tinygltf::Model& model, const std::vector<int>& parent,
                            std::vector<std::string>& log) {
  std::vector<int> roots;
  if (model.scenes.empty()) {
    for (size_t i = 0; i < parent.size(); ++i)
      if (parent[i] == -1) roots.push_back(int(i));
    log.push_back(fmt::format("no scenes in file: drawing all {} root nodes", roots.size()));
    return roots;
  }
  const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
  const tinygltf::Scene& scene = at(model.scenes, sceneIndex, "scene");
  std::vector<bool> listed(model.nodes.size(), false);
  for (int root : scene.nodes) {
    at(model.nodes, root, "node");
    if (parent[size_t(root)] != -1) fail("scene {} lists node {}, which is not a root node", sceneIndex, root);
    if (listed[size_t(root)]) fail("scene {} lists node {} twice", sceneIndex, root);
    listed[size_t(root)] = true;
    roots.push_back(root);
  }
  if (model.scenes.size() > 1) log.push_back(fmt::format("drawing scene {} of {}", sceneIndex, model.scenes.size()));
  return roots;
}

}  // namespace

glm::dmat4 localTransform(const tinygltf::Node& node, int index) {
  if (!allFinite(node.matrix) || !allFinite(node.translation) || !allFinite(node.rotation) || !allFinite(node.scale))
    fail("node {} has a non-finite transform", index);

  // `matrix` is column-major, like glm (§3.5.3).
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) fail("node {} matrix has {} numbers, not 16", index, node.matrix.size());
    return glm::make_mat4(node.matrix.data());
  }

  // TRS: T * R * S, rotation a unit quaternion stored XYZW.
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) fail("node {} translation has {} numbers, not 3", index, node.translation.size());
    t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) fail("node {} rotation has {} numbers, not 4", index, node.rotation.size());
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // (w, x, y, z)
    const double length = glm::length(q);
    if (!(length > 0.0)) fail("node {} rotation is a zero quaternion", index);
    r = glm::mat4_cast(q / length);  // renormalise: exporters round the quaternion
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) fail("node {} scale has {} numbers, not 3", index, node.scale.size());
    s = glm::scale(glm::dmat4(1.0), glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  }
  return t * r * s;
}

std::vector<PlacedNode> placeSceneNodes(const tinygltf::Model& model, std::vector<std::string>& log) {
  // Check the graph as a whole, reachable or not.
  const std::vector<int> parent = parentsOf(model.nodes);
  checkAcyclicAndShallow(parent);

  // Depth-first from each root, parent before children; global = parent * local.
  std::vector<PlacedNode> placed;
  std::vector<PlacedNode> stack;
  for (int root : sceneRoots(model, parent, log)) stack.push_back({root, glm::dmat4(1.0)});
  std::reverse(stack.begin(), stack.end());  // keep the file's order of roots
  while (!stack.empty()) {
    PlacedNode item = stack.back();
    stack.pop_back();
    const tinygltf::Node& node = model.nodes[size_t(item.index)];
    item.worldFromNode = item.worldFromNode * localTransform(node, item.index);
    placed.push_back(item);
    for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
      stack.push_back({*child, item.worldFromNode});
  }
  return placed;
}

}  // namespace sl::gltf
