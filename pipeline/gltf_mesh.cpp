#include "pipeline/gltf_mesh.h"

#include "pipeline/gltf_accessor.h"
#include "pipeline/gltf_common.h"

#include <glm/gtc/matrix_inverse.hpp>

#include <cmath>
#include <limits>
#include <numeric>

namespace sl::gltf {

namespace {

// ---- Attributes ----------------------------------------------------------------

struct Attributes {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;    // empty when the primitive has none
  std::vector<glm::vec2> texcoords;  // empty when the primitive has none
};

int attributeAccessor(const tinygltf::Primitive& primitive, const char* name) {
  auto it = primitive.attributes.find(name);
  return it == primitive.attributes.end() ? -1 : it->second;
}

template <class Vec>
std::vector<Vec> toVectors(const std::vector<float>& flat) {
  constexpr int n = Vec::length();
  std::vector<Vec> out(flat.size() / n);
  for (size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < n; ++c) out[i][c] = flat[i * n + size_t(c)];
  return out;
}

Attributes readAttributes(const tinygltf::Model& model, const tinygltf::Primitive& primitive, int positionAccessor,
                          PrimitiveStats& stats) {
  for (const char* name : {"POSITION", "NORMAL", "TEXCOORD_0"})
    if (int accessor = attributeAccessor(primitive, name); accessor >= 0 && readsAsZeros(model, accessor))
      ++stats.zeroFilledAttributes;
  Attributes a;
  a.positions = toVectors<glm::vec3>(readFloatAccessor(model, positionAccessor, AccessorUse::Position));
  if (int normal = attributeAccessor(primitive, "NORMAL"); normal >= 0)
    a.normals = toVectors<glm::vec3>(readFloatAccessor(model, normal, AccessorUse::Normal));
  if (int texcoord = attributeAccessor(primitive, "TEXCOORD_0"); texcoord >= 0)
    a.texcoords = toVectors<glm::vec2>(readFloatAccessor(model, texcoord, AccessorUse::Texcoord));

  // All attribute accessors of a primitive MUST have the same count (§3.7.2.1).
  if (!a.normals.empty() && a.normals.size() != a.positions.size())
    fail("NORMAL has {} elements but POSITION has {}", a.normals.size(), a.positions.size());
  if (!a.texcoords.empty() && a.texcoords.size() != a.positions.size())
    fail("TEXCOORD_0 has {} elements but POSITION has {}", a.texcoords.size(), a.positions.size());
  return a;
}

// ---- Topology (§3.7.2.1 "Topology types") ----------------------------------------

std::vector<uint32_t> vertexSequence(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                     size_t vertexCount) {
  if (primitive.indices < 0) {
    std::vector<uint32_t> sequence(vertexCount);
    std::iota(sequence.begin(), sequence.end(), 0u);
    return sequence;
  }
  std::vector<uint32_t> sequence = readIndexAccessor(model, primitive.indices);
  for (uint32_t index : sequence)
    if (index >= vertexCount) fail("index {} is beyond the vertex count {}", index, vertexCount);
  return sequence;
}

std::vector<uint32_t> triangleList(std::vector<uint32_t> v, int mode) {
  const size_t n = v.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (n == 0 || n % 3 != 0) fail("TRIANGLES primitive has {} indices, not a non-zero multiple of 3", n);
    return v;
  }
  if (n < 3) fail("triangle strip or fan has {} indices, fewer than 3", n);
  std::vector<uint32_t> list;
  list.reserve((n - 2) * 3);
  for (size_t i = 0; i + 2 < n; ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)  // p_i = {v_i, v_i+(1+i%2), v_i+(2-i%2)}
      list.insert(list.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
    else  // fan: p_i = {v_i+1, v_i+2, v_0}
      list.insert(list.end(), {v[i + 1], v[i + 2], v[0]});
  }
  return list;
}

// ---- World space -------------------------------------------------------------------

bool isFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

glm::vec3 unitOrUp(const glm::dvec3& v, size_t* repaired) {
  const double length = glm::length(v);
  if (std::isfinite(length) && length > 0.0) {
    const glm::vec3 unit(v / length);
    if (isFinite(unit)) return unit;
  }
  if (repaired) ++*repaired;
  return glm::vec3(0.0f, 1.0f, 0.0f);
}

// The matrix for normals: inverse transpose of the linear part. A singular
// transform (one axis scaled to zero) has no inverse; its cofactor matrix,
// which equals det * inverse transpose when the inverse exists, still maps
// normals of the flattened surface to the remaining direction.
glm::dmat3 normalFromNode(const glm::dmat3& linear) {
  const double det = glm::determinant(linear);
  if (std::abs(det) > 1e-300) return glm::inverseTranspose(linear);
  const glm::dvec3 c0 = linear[0], c1 = linear[1], c2 = linear[2];
  return glm::dmat3(glm::cross(c1, c2), glm::cross(c2, c0), glm::cross(c0, c1));
}

// Keeps the triangles whose three corners are finite; returns how many went.
size_t dropNonFiniteTriangles(const std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices) {
  size_t kept = 0;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    if (!isFinite(positions[a]) || !isFinite(positions[b]) || !isFinite(positions[c])) continue;
    indices[kept++] = a;
    indices[kept++] = b;
    indices[kept++] = c;
  }
  const size_t dropped = (indices.size() - kept) / 3;
  indices.resize(kept);
  return dropped;
}

// Removes vertices no triangle uses (e.g. the non-finite ones) and renumbers.
void compactVertices(MeshInstance& mesh) {
  constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> newIndex(mesh.positions.size(), kUnused);
  MeshInstance compact;
  for (uint32_t& index : mesh.indices) {
    if (newIndex[index] == kUnused) {
      newIndex[index] = uint32_t(compact.positions.size());
      compact.positions.push_back(mesh.positions[index]);
      compact.normals.push_back(mesh.normals[index]);
      if (!mesh.texcoords.empty()) compact.texcoords.push_back(mesh.texcoords[index]);
    }
    index = newIndex[index];
  }
  mesh.positions = std::move(compact.positions);
  mesh.normals = std::move(compact.normals);
  mesh.texcoords = std::move(compact.texcoords);
}

// No NORMAL: one vertex per triangle corner, each with its face normal
// (§3.7.2.1: "client implementations MUST calculate flat normals").
// Degenerate triangles get +Y.
void unindexWithFlatNormals(MeshInstance& mesh, const std::vector<glm::vec2>& texcoords) {
  MeshInstance flat;
  flat.positions.reserve(mesh.indices.size());
  flat.normals.reserve(mesh.indices.size());
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::dvec3 p0 = mesh.positions[mesh.indices[t]];
    const glm::dvec3 p1 = mesh.positions[mesh.indices[t + 1]];
    const glm::dvec3 p2 = mesh.positions[mesh.indices[t + 2]];
    const glm::vec3 normal = unitOrUp(glm::cross(p1 - p0, p2 - p0), nullptr);  // CCW: right-hand rule
    for (size_t k = 0; k < 3; ++k) {
      flat.positions.push_back(mesh.positions[mesh.indices[t + k]]);
      flat.normals.push_back(normal);
      if (!texcoords.empty()) flat.texcoords.push_back(texcoords[mesh.indices[t + k]]);
    }
  }
  mesh.positions = std::move(flat.positions);
  mesh.normals = std::move(flat.normals);
  mesh.texcoords = std::move(flat.texcoords);
  mesh.indices.resize(mesh.positions.size());
  std::iota(mesh.indices.begin(), mesh.indices.end(), 0u);
  mesh.hasFlatNormals = true;
}

std::string instanceName(const tinygltf::Model& model, const PlacedNode& node, int meshIndex) {
  const std::string& nodeName = model.nodes[size_t(node.index)].name;
  if (!nodeName.empty()) return nodeName;
  const std::string& meshName = model.meshes[size_t(meshIndex)].name;
  return meshName.empty() ? "mesh" + std::to_string(meshIndex) : meshName;
}

}  // namespace

std::optional<MeshInstance> buildInstance(const tinygltf::Model& model, const PlacedNode& node, int meshIndex,
                                          int primitiveIndex, PrimitiveStats& stats) {
  const tinygltf::Mesh& mesh = at(model.meshes, meshIndex, "mesh");
  const tinygltf::Primitive& primitive = mesh.primitives[size_t(primitiveIndex)];
  try {
    // Skip what glTF does not draw as triangles (§3.7.2.1, §3.9.7).
    const int mode = primitive.mode;
    if (mode < TINYGLTF_MODE_POINTS || mode > TINYGLTF_MODE_TRIANGLE_FAN) fail("unknown mode {}", mode);
    if (mode < TINYGLTF_MODE_TRIANGLES) {
      ++stats.pointAndLinePrimitives;
      return std::nullopt;
    }
    const int positionAccessor = attributeAccessor(primitive, "POSITION");
    if (positionAccessor < 0) {  // "SHOULD skip primitive's rendering"
      ++stats.primitivesWithoutPosition;
      return std::nullopt;
    }
    if (primitive.material >= 0) at(model.materials, primitive.material, "material");

    // Read and assemble triangles.
    Attributes attributes = readAttributes(model, primitive, positionAccessor, stats);
    MeshInstance out;
    out.indices = triangleList(vertexSequence(model, primitive, attributes.positions.size()), mode);

    // Transform: skinned meshes ignore their node's transform (§3.7.3.2) and
    // are drawn unskinned, i.e. in bind pose, in mesh space.
    const tinygltf::Node& gltfNode = model.nodes[size_t(node.index)];
    if (gltfNode.skin >= 0) ++stats.skinnedInstances;
    if (!primitive.targets.empty()) ++stats.morphedPrimitives;
    const glm::dmat4 worldFromMesh = gltfNode.skin >= 0 ? glm::dmat4(1.0) : node.worldFromNode;
    const glm::dmat3 linear(worldFromMesh);

    // A negative determinant makes front faces clockwise (§3.7.4); swap two
    // corners so every instance is counter-clockwise again.
    if (glm::determinant(linear) < 0.0)
      for (size_t t = 0; t + 2 < out.indices.size(); t += 3) std::swap(out.indices[t + 1], out.indices[t + 2]);

    out.positions.resize(attributes.positions.size());
    for (size_t i = 0; i < out.positions.size(); ++i)
      out.positions[i] = glm::vec3(worldFromMesh * glm::dvec4(glm::dvec3(attributes.positions[i]), 1.0));
    const size_t dropped = dropNonFiniteTriangles(out.positions, out.indices);
    stats.nonFiniteTriangles += dropped;

    // Normals: given ones by the inverse transpose, else flat (§3.7.2.1).
    if (attributes.normals.empty()) {
      // The indexed positions are kept for positions-only passes, unless a
      // dropped triangle left unused (non-finite) ones among them.
      if (dropped == 0) {
        out.sharedPositions = out.positions;
        out.sharedIndices = out.indices;
      }
      unindexWithFlatNormals(out, attributes.texcoords);
      ++stats.flatShadedPrimitives;
    } else {
      const glm::dmat3 normalMatrix = normalFromNode(linear);
      out.normals.resize(attributes.normals.size());
      for (size_t i = 0; i < out.normals.size(); ++i)
        out.normals[i] = unitOrUp(normalMatrix * glm::dvec3(attributes.normals[i]), &stats.repairedNormals);
      out.texcoords = std::move(attributes.texcoords);
      if (dropped > 0) compactVertices(out);
    }

    out.name = instanceName(model, node, meshIndex);
    out.nodeIndex = node.index;
    out.meshIndex = meshIndex;
    out.primitiveIndex = primitiveIndex;
    out.materialIndex = primitive.material;
    out.updateBounds();
    return out;
  } catch (const FormatError& e) {
    fail("mesh {} primitive {}: {}", meshIndex, primitiveIndex, e.what());
  }
}

}  // namespace sl::gltf
