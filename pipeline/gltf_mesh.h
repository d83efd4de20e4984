// Internal to the glTF loader: one mesh primitive, drawn by one node, baked
// into a world-space MeshInstance (glTF 2.0 §3.7.2, §3.7.4).
//
// Steps: read and check the attributes and indices; turn strips and fans
// into a triangle list; undo the winding flip of a mirroring node transform;
// transform to world space; drop triangles with non-finite positions;
// transform normals by the inverse transpose, or compute flat normals on
// un-indexed vertices when the primitive has none (§3.7.2.1).
#pragma once

#include "pipeline/gltf_nodes.h"
#include "pipeline/scene.h"

#include <tiny_gltf.h>

#include <cstddef>
#include <optional>

namespace sl::gltf {

/// What the loader skipped or repaired, summed over primitives, for the log.
struct PrimitiveStats {
  size_t pointAndLinePrimitives = 0;  ///< POINTS, LINES, LINE_LOOP, LINE_STRIP: not drawn
  size_t primitivesWithoutPosition = 0;
  size_t nonFiniteTriangles = 0;    ///< dropped: a corner had a NaN or infinite position
  size_t repairedNormals = 0;       ///< non-finite or zero normals replaced by +Y
  size_t skinnedInstances = 0;      ///< drawn unskinned, in bind pose
  size_t morphedPrimitives = 0;     ///< morph targets ignored (drawn with weights 0)
  size_t flatShadedPrimitives = 0;  ///< no NORMAL: flat normals computed
  size_t zeroFilledAttributes = 0;  ///< accessors without data, read as zeros
};

/// The instance of primitive `primitiveIndex` of mesh `meshIndex` as drawn by
/// `node`, or nullopt when glTF says to skip it (no triangles, no POSITION).
/// Throws FormatError on malformed data.
std::optional<MeshInstance> buildInstance(const tinygltf::Model& model, const PlacedNode& node, int meshIndex,
                                          int primitiveIndex, PrimitiveStats& stats);

}  // namespace sl::gltf
