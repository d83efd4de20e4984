// Shadow-volume geometry on the CPU (lecture, "Shadow Volumes"; Crow 1977;
// Bergeron 1986 for the counting method of open and non-manifold meshes).
//
// Everything here is world space and pure: a mesh's triangles and a light in,
// homogeneous vertices and triangle indices out. Points at infinity are w = 0
// vertices (the light's direction for a directional light, the direction
// away from the light for a point or spot light), so the volumes reach
// infinity exactly and the rasterizer's homogeneous clipping cuts them.
//
// Orientation: every volume face is counter-clockwise seen from outside its
// volume, so that GL's front faces are the ones the eye enters a volume by.
// A triangle "made to face the light" is taken in its own order when its
// front faces the light and in reversed order otherwise; its volume is the
// infinite prism behind it, bounded by the triangle (the light cap), three
// side quads and the triangle pushed to infinity (the dark cap).
//
// Volume modes:
//   triangles   every light-facing triangle gives its three side quads;
//               a point's count is the number of light-facing triangles
//               between it and the light.
//   silhouette  closed meshes: a quad only on edges with exactly one
//               light-facing triangle, oriented by it (on a closed
//               two-manifold mesh: the edges between a lit and an unlit
//               face). An open edge of a lit triangle is one (its missing
//               neighbour taken as unlit); an edge of two or more lit
//               triangles is none. Right where every casting triangle faces
//               the light and every edge has at most two; wrong where an
//               unlit open surface casts alone (it makes no volume) and at
//               non-manifold edges of several lit triangles (unclosed volumes).
//   general     every edge gets the counter c_e = sum over its triangles,
//               each made to face the light, of +1 when the triangle runs
//               the edge in the edge's chosen direction and -1 otherwise;
//               the quad is emitted |c_e| times, reversed when c_e < 0.
//               Since each triangle's prism is closed, the sum of the
//               prisms' faces is a sum of closed volumes, and a point's
//               count is the number of triangles (of either facing) between
//               it and the light: right for open and non-manifold meshes.
// Triangles edge-on to the light (zero facing) make no volume in the
// triangles and general modes (their prism is empty) and count as facing
// away in the silhouette mode.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/scene.h"

namespace sl::volumes {

enum class VolumeMode { Triangles, Silhouette, General };
// "triangles", "silhouette", "general"; InputError for anything else.
VolumeMode volumeModeFromName(std::string_view name);

// Which way a triangle's front face looks relative to the light.
enum class Facing : uint8_t { Light, Away, EdgeOn };

// The light as the extrusion sees it.
struct ExtrusionLight {
  bool directional = false;
  glm::dvec3 position{0.0};   // point and spot lights
  glm::dvec3 direction{0.0};  // directional: the way the light travels
};
ExtrusionLight extrusionLightOf(const Light& light);

// A mesh with vertices welded by exact position: triangles index `positions`;
// sourceTriangle[t] is triangle t's index in the mesh it was welded from.
struct WeldedMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint32_t> sourceTriangle;
};
// Welds equal positions (bit for bit, +0 and -0 alike) in first-seen order;
// drops triangles that use one welded vertex twice.
WeldedMesh weldMesh(std::span<const glm::vec3> positions, std::span<const uint32_t> indices);

// Facing of every triangle, decided in double from the triangle's plane.
std::vector<Facing> triangleFacings(const WeldedMesh& mesh, const ExtrusionLight& light);

// A side quad to draw: the edge from..to (as run by a triangle made to face
// the light) extruded away from the light, `multiplicity` times.
struct SideQuad {
  uint32_t from = 0, to = 0;
  int multiplicity = 1;
  bool operator==(const SideQuad&) const = default;
};

// The side quads of a mode, in a deterministic order (first use of an edge).
std::vector<SideQuad> sideQuads(const WeldedMesh& mesh, std::span<const Facing> facings, VolumeMode mode);

// The triangles that make a volume in a mode (and so give caps, and a count
// to the eye correction), by index into mesh.triangles.
std::vector<uint32_t> volumeTriangles(const WeldedMesh& mesh, std::span<const Facing> facings, VolumeMode mode);

// Drawable volume geometry: vertex i < n is positions[i] with w = 1, vertex
// n + i is its extrusion to infinity with w = 0 (one vertex for all of them
// for a directional light). Side and cap triangle lists index `vertices`.
struct VolumeGeometry {
  // Set before appending. true: a quad of multiplicity k is in `sides` k
  // times (GL's stencil adds one per fragment). false: once, with k in
  // sideSteps (for the stencil stage's add-k extension, StencilFace::opValue).
  bool repeatMultiples = true;
  std::vector<glm::vec4> vertices;
  std::vector<uint32_t> sides;  // triangle list: every side quad
  std::vector<int> sideSteps;   // repeatMultiples false: per side triangle, its quad's multiplicity
  std::vector<uint32_t> caps;   // triangle list: light and dark caps
  // Per cap triangle: the mesh id and source triangle of a light cap (the
  // surface it lies on); {-2, -2} for a dark cap (no pixel, not even the
  // background's -1, has it).
  std::vector<std::array<int32_t, 2>> capSource;
  int64_t sideQuadCount = 0;    // quads drawn, multiplicities included
};

// Which caps to emit: the light caps (the volume triangles themselves) and
// the dark caps (their extrusions, reversed). LightAndFiniteDark: the dark
// caps with a vertex of finite reach only, so the light caps alone without
// a reach (z-pass: an eye ray can leave a clamped volume through a finite
// dark cap, never through one at infinity).
enum class Caps { None, LightAndDark, LightAndFiniteDark };

// Appends one mesh's volume for `light` to `geometry`; meshId names the
// mesh in capSource. `reach` (empty: every vertex at infinity) gives per
// welded vertex how far its extrusion goes (volume_culling.h computes it):
// infinity is the w = 0 vertex; a finite reach r puts it at p + r d
// (directional: world units along the light's direction d) or at
// L + r (p - L) (point and spot lights: r > 1, a scale from the light).
// Triangles with a repeated vertex index (a directional light's quads and
// dark caps at infinity) are left out; a quad whose ends reach differently
// stays in the plane of the light and its edge, so volumes stay closed.
void appendVolume(const WeldedMesh& mesh, int32_t meshId, const ExtrusionLight& light, VolumeMode mode, Caps caps,
                  VolumeGeometry& geometry, std::span<const double> reach = {});

// How many volumes of this mode contain world point p: the triangles of
// volumeTriangles crossed by the segment p -> light (the ray to infinity
// for a directional light). The z-pass eye correction.
int volumesContaining(const WeldedMesh& mesh, const ExtrusionLight& light, VolumeMode mode, const glm::dvec3& p);

// Whether the shadow volume of anything inside the box [lo, hi] can reach
// the rectangle `corners` (the camera's near plane in world space, corners
// in order around it): whether the box meets the convex hull of the
// rectangle and the light (for a directional light, the rectangle swept
// towards the light). Conservative: only the hull's and the box's face
// planes are tried as separating planes, and a light in the rectangle's
// plane answers true.
bool volumeMayReachRectangle(const glm::dvec3& lo, const glm::dvec3& hi, const ExtrusionLight& light,
                             const std::array<glm::dvec3, 4>& corners);

}  // namespace sl::volumes
