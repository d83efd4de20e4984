// Culling and clamping of shadow volumes (CC shadow volumes: Lloyd, Wend,
// Govindaraju and Manocha 2004; clamping to the receivers' bounds as in
// Eisemann and Decoret 2006 and Stich, Waechter and Keller 2007), on the CPU
// in world space, per welded mesh and light. Nothing here draws except
// renderCasterCullingMap.
//
// Two tests remove a triangle's volume, one shortens it:
//   caster culling (Lloyd et al.): a triangle wholly in shadow (every texel
//     of its footprint in a coarse depth map from the light, dilated by one
//     texel, holds a surface in front of the triangle's nearest point) makes
//     no volume. Its volume lies inside the volume of the surface that
//     shadows it (that surface is crossed by every ray from the triangle to
//     the light), so no count goes from nonzero to zero. Conservative up to
//     the map's sampling: a map texel's depth is its centre's, so a hole in
//     the occluder (or a crease of the nearest surface) narrower than a
//     texel, between texel centres, is taken as closed. For general volumes
//     the away-facing triangles of a closed mesh oriented outwards count as
//     wholly in shadow too, exactly: a ray from one towards the light runs
//     into the mesh and leaves it through a light-facing triangle.
//   receiver culling: the only receivers are the G-buffer's visible points.
//     A light-space grid (ReceiverGrid) holds, per cell, the farthest
//     receiver's depth from the light. A triangle whose footprint holds no
//     receiver beyond its nearest point shadows no visible point: no volume.
//   clamping: the other triangles' volumes end just beyond the farthest
//     receiver of their footprint instead of at infinity (finite dark caps).
// Footprints: a triangle's shadow (the rays from the light through it)
// falls in the bounding box of its vertices' projections: the light's
// direction projects it orthographically; a point or spot light centrally
// onto the face of a cube around the light whose major-axis cone holds all
// three vertices (the cone is convex, and the central projection maps the
// triangle onto the triangle of the projected vertices). The box grows by
// one cell for rounding. A triangle that spans cube faces or touches the
// light has no footprint: it keeps its infinite volume.
// Reach: a directional light's vertex v extrudes to v + t d (d the unit
// direction of travel); a point light's to L + s (v - L). Triangle T needs
// t_T = farthest - nearest(T) (depths dot(p, d)), or s_T = farthest /
// nearest(T) (distances from L, nearest the exact closest point of T).
// Every welded vertex takes the largest need of the volume triangles using
// it, so the triangles sharing an edge build the same quad and the volume
// stays closed (finite and infinite vertices mix: a quad stays in the plane
// of the light and its edge). Along any light ray through T the far cap lies
// at least at T's need: for a directional light the cap's t is the
// barycentric mean of the t_i, for a point light its scale 1 / sum(alpha_i /
// s_i), both at least min t_i, min s_i. A margin (kReachMargin and
// kMarginOfSceneSize) keeps receivers on the cap inside.
// Modes: culling removes triangles from the mesh given to appendVolume, so
// triangles and general volumes stay exact for the remaining triangles.
// Removing part of a surface cuts it open, and in the general method every
// cut edge whose counter was 0 gets a quad: there each combination of the
// three removals is tried per mesh and the one leaving the fewest quads is
// applied (often none, or only the closed meshes' away-facing halves);
// silhouette volumes are only clamped, never culled (removing a triangle
// would open the closed mesh they rely on). Triangles volumes count only
// light-facing triangles, so their caster map holds only light-facing
// surfaces (renderCasterCullingMap).
// The eye: z-pass starts from the number of volumes holding the eye
// (volume_geometry.h volumesContaining, on infinite volumes). A mesh with a
// volume that holds the eye (when CullOptions::eye is set) is left whole and
// unclamped, so that count stays right; other meshes' volumes cannot hold
// the eye, culled or clamped (a clamped volume lies inside the infinite one).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/render_context.h"
#include "techniques/light_depth_map.h"
#include "techniques/shadow_volumes/volume_geometry.h"

namespace sl::volumes {

// Receivers on the cap must lie inside: the reach grows by this factor...
inline constexpr double kReachMargin = 1.001;
// ...plus this share of the scene's bounding diagonal (world units): float
// rounding of the G-buffer's positions and of the cap's vertices, and depth
// separation of the cap from the receiver in the depth test.
inline constexpr double kMarginOfSceneSize = 1e-3;

// The farthest visible receiver per light-space cell. kCells per side: the
// grid only bounds the cap's depth, so it can be coarse (a cell of 1/64 of
// the scene); finer cells find nearer caps at more cost per triangle.
class ReceiverGrid {
 public:
  static constexpr int kCells = 64;

  // Directional lights: an orthographic grid over the scene's box projected
  // along the light; point and spot lights: six cube faces around it.
  ReceiverGrid(const ExtrusionLight& light, const glm::dvec3& sceneMin, const glm::dvec3& sceneMax);

  // A receiver: dot(p, d) for a directional light, |p - L| otherwise.
  void add(const glm::dvec3& pWorld);
  double depthOf(const glm::dvec3& pWorld) const;

  // The farthest receiver depth over the triangle's footprint, dilated by
  // one cell; -infinity when it holds none; nullopt when the triangle has
  // no footprint (it spans cube faces or touches a point light).
  std::optional<double> farthestBehind(const std::array<glm::dvec3, 3>& triangle) const;

 private:
  struct CellRange {
    int face = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  // Continuous cell coordinates of p on `face` (directional: face 0).
  glm::dvec2 cellCoordinates(int face, const glm::dvec3& pWorld) const;
  std::optional<CellRange> footprint(const std::array<glm::dvec3, 3>& triangle) const;
  double& cell(int face, int x, int y) { return farthest_[(size_t(face) * kCells + size_t(y)) * kCells + size_t(x)]; }
  double cell(int face, int x, int y) const {
    return farthest_[(size_t(face) * kCells + size_t(y)) * kCells + size_t(x)];
  }

  ExtrusionLight light_;
  // Directional: the grid's axes across the light and the box they span.
  glm::dvec3 acrossU_{0.0}, acrossV_{0.0};
  glm::dvec2 lo_{0.0}, cellSize_{1.0};
  std::vector<double> farthest_;
};

// The grid of the G-buffer's visible points (position w = 1; others skipped).
ReceiverGrid receiverGridOf(const ExtrusionLight& light, std::span<const glm::vec4> positions,
                            const glm::dvec3& sceneMin, const glm::dvec3& sceneMax);

// The triangle's nearest depth from the light: min dot(v, d) over its
// vertices (directional), or the distance from L to its closest point.
double nearestDepth(const ExtrusionLight& light, const std::array<glm::dvec3, 3>& triangle);

// Caster culling's map: a coarse depth map from the light (fitLightView),
// every face for general volumes, light-facing faces only for triangles
// volumes (they make the only volumes there). kCasterMapSize texels a side:
// a texel is the resolution of the test, not of any shadow.
inline constexpr int kCasterMapSize = 512;
void renderCasterCullingMap(RenderContext& context, const Scene& scene, const Light& light, VolumeMode mode,
                            LightDepthMap& map);

// Whether the triangle lies wholly in shadow in the map: every texel of
// its footprint, dilated by one, holds a depth in front of the window depth
// of its nearest vertex moved marginWorld towards the light. False when a
// vertex lies outside the map's frustum.
bool whollyInShadow(const LightDepthMap& map, const ExtrusionLight& light, const std::array<glm::dvec3, 3>& triangle,
                    double marginWorld);

// What one light's culling and clamping did, summed over meshes.
struct CullCounts {
  int64_t inShadow = 0;         // volume triangles culled by the caster map
  int64_t noReceiver = 0;       // volume triangles with no receiver beyond them
  int64_t clampedVertices = 0;  // welded vertices given a finite reach
};

struct CullOptions {
  VolumeMode mode = VolumeMode::General;
  const LightDepthMap* casterMap = nullptr;   // caster culling when set
  const ReceiverGrid* receivers = nullptr;    // receiver culling and clamping when set
  double marginWorld = 0.0;                   // world units, kMarginOfSceneSize x the scene's diagonal
  std::optional<glm::dvec3> eye;              // z-pass: leave meshes whose volumes hold it whole
};

// A mesh ready for appendVolume: the triangles left, and the reach of
// every welded vertex (kInfiniteReach, or as in volume_geometry.h).
struct CulledMesh {
  WeldedMesh mesh;
  std::vector<double> reach;
};

// The reach of a vertex that stays at infinity (w = 0).
inline constexpr double kInfiniteReach = INFINITY;

// The reach triangle T needs for receivers as far as `farthest` (its
// nearest depth `nearest`, both as ReceiverGrid::depthOf), margins included.
double neededReach(const ExtrusionLight& light, double nearest, double farthest, double marginWorld);

CulledMesh cullAndClamp(const WeldedMesh& mesh, const ExtrusionLight& light, const CullOptions& options,
                        CullCounts& counts);

}  // namespace sl::volumes
