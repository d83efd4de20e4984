// Test helpers: topology and orientation of a mesh instance.
//
// Edges are counted after welding vertices by position (quantised to a grid
// of `quantum`), so normal and UV seams do not count as holes; this is the
// measure the scenes' SOURCE.md files use.
#pragma once

#include "pipeline/scene.h"

#include <cstddef>

namespace sl::test {

struct EdgeReport {
  size_t edges = 0;         ///< distinct undirected edges
  size_t boundary = 0;      ///< used by one triangle
  size_t nonManifold = 0;   ///< used by more than two triangles
  size_t inconsistent = 0;  ///< used twice in the same direction (flipped neighbour)
  bool closed() const { return edges > 0 && boundary == 0 && nonManifold == 0 && inconsistent == 0; }
};

EdgeReport weldedEdges(const MeshInstance& mesh, float quantum);

/// Sum over triangles of det(p0, p1, p2) / 6: the enclosed volume, positive
/// when a closed mesh is counter-clockwise seen from outside.
double signedVolume(const MeshInstance& mesh);

}  // namespace sl::test
