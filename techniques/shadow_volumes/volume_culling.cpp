#include "techniques/shadow_volumes/volume_culling.h"

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace sl::volumes {

namespace {

constexpr double kNoReceiver = -std::numeric_limits<double>::infinity();

glm::dvec3 anyPerpendicular(const glm::dvec3& v) {
  return std::abs(v.y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
}

// Cube face f around a point light: major axis f / 2, sign + for even f.
// The face's coordinates of r: (r[f/2+1], r[f/2+2]) / ma, in [-1, 1] inside
// its cone; ma = the signed major coordinate.
struct FaceCoordinates {
  double ma = 0.0, s = 0.0, t = 0.0;
};
FaceCoordinates faceCoordinates(int face, const glm::dvec3& r) {
  const int axis = face / 2;
  const double ma = (face % 2 == 0 ? 1.0 : -1.0) * r[axis];
  return {ma, r[(axis + 1) % 3], r[(axis + 2) % 3]};
}

// Whether r lies in face f's cone, its other coordinates within
// (1 + slack) |ma|.
bool inFaceCone(const FaceCoordinates& c, double slack) {
  const double bound = c.ma * (1.0 + slack);
  return c.ma > 0.0 && std::abs(c.s) <= bound && std::abs(c.t) <= bound;
}

int clampCell(double x) { return std::clamp(int(std::floor(x)), 0, ReceiverGrid::kCells - 1); }

// Distance from p to segment a-b.
double segmentDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double lengthSquared = glm::dot(ab, ab);
  const double t = lengthSquared > 0.0 ? std::clamp(glm::dot(p - a, ab) / lengthSquared, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

}  // namespace

// ---- The receiver grid -------------------------------------------------------------

ReceiverGrid::ReceiverGrid(const ExtrusionLight& light, const glm::dvec3& sceneMin, const glm::dvec3& sceneMax)
    : light_(light) {
  if (light.directional) {
    light_.direction = glm::normalize(light.direction);
    acrossU_ = glm::normalize(glm::cross(light_.direction, anyPerpendicular(light_.direction)));
    acrossV_ = glm::cross(light_.direction, acrossU_);
    // The box's corners across the light bound every receiver and caster.
    glm::dvec2 hi(-INFINITY);
    lo_ = glm::dvec2(INFINITY);
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 corner((i & 1) ? sceneMax.x : sceneMin.x, (i & 2) ? sceneMax.y : sceneMin.y,
                              (i & 4) ? sceneMax.z : sceneMin.z);
      const glm::dvec2 across(glm::dot(corner, acrossU_), glm::dot(corner, acrossV_));
      lo_ = glm::min(lo_, across);
      hi = glm::max(hi, across);
    }
    const double floorSize = 1e-9 * std::max(1.0, glm::length(sceneMax - sceneMin));
    cellSize_ = glm::max(hi - lo_, glm::dvec2(floorSize)) / double(kCells);
  }
  const int faces = light.directional ? 1 : 6;
  farthest_.assign(size_t(faces) * kCells * kCells, kNoReceiver);
}

double ReceiverGrid::depthOf(const glm::dvec3& pWorld) const {
  return light_.directional ? glm::dot(pWorld, light_.direction) : glm::length(pWorld - light_.position);
}

glm::dvec2 ReceiverGrid::cellCoordinates(int face, const glm::dvec3& pWorld) const {
  if (light_.directional) {
    return (glm::dvec2(glm::dot(pWorld, acrossU_), glm::dot(pWorld, acrossV_)) - lo_) / cellSize_;
  }
  const FaceCoordinates c = faceCoordinates(face, pWorld - light_.position);
  return (glm::dvec2(c.s, c.t) / c.ma + 1.0) * (0.5 * kCells);
}

void ReceiverGrid::add(const glm::dvec3& pWorld) {
  const double depth = depthOf(pWorld);
  auto record = [&](int face) {
    const glm::dvec2 xy = cellCoordinates(face, pWorld);
    double& farthest = cell(face, clampCell(xy.x), clampCell(xy.y));
    farthest = std::max(farthest, depth);
  };
  if (light_.directional) {
    record(0);
    return;
  }
  // A receiver on (or, by rounding, next to) a face boundary goes into
  // every face that may claim the caster above it.
  for (int face = 0; face < 6; ++face)
    if (inFaceCone(faceCoordinates(face, pWorld - light_.position), 1e-6)) record(face);
}

std::optional<ReceiverGrid::CellRange> ReceiverGrid::footprint(const std::array<glm::dvec3, 3>& triangle) const {
  int face = 0;
  if (!light_.directional) {
    // The one face whose cone holds all three vertices (none at the light).
    for (face = 0; face < 6; ++face) {
      if (std::all_of(triangle.begin(), triangle.end(), [&](const glm::dvec3& v) {
            return inFaceCone(faceCoordinates(face, v - light_.position), 0.0);
          })) {
        break;
      }
    }
    if (face == 6) return std::nullopt;
  }
  glm::dvec2 lo(INFINITY), hi(-INFINITY);
  for (const glm::dvec3& v : triangle) {
    const glm::dvec2 xy = cellCoordinates(face, v);
    lo = glm::min(lo, xy);
    hi = glm::max(hi, xy);
  }
  // One cell more on each side: rounding of both projections.
  constexpr int kLast = kCells - 1;
  return CellRange{face, std::max(clampCell(lo.x) - 1, 0), std::max(clampCell(lo.y) - 1, 0),
                   std::min(clampCell(hi.x) + 1, kLast), std::min(clampCell(hi.y) + 1, kLast)};
}

std::optional<double> ReceiverGrid::farthestBehind(const std::array<glm::dvec3, 3>& triangle) const {
  const std::optional<CellRange> range = footprint(triangle);
  if (!range) return std::nullopt;
  double farthest = kNoReceiver;
  for (int y = range->y0; y <= range->y1; ++y)
    for (int x = range->x0; x <= range->x1; ++x) farthest = std::max(farthest, cell(range->face, x, y));
  return farthest;
}

ReceiverGrid receiverGridOf(const ExtrusionLight& light, std::span<const glm::vec4> positions,
                            const glm::dvec3& sceneMin, const glm::dvec3& sceneMax) {
  ReceiverGrid grid(light, sceneMin, sceneMax);
  for (const glm::vec4& p : positions)
    if (p.w > 0.0f) grid.add(glm::dvec3(p));
  return grid;
}

// ---- Depths and reach ---------------------------------------------------------------

double nearestDepth(const ExtrusionLight& light, const std::array<glm::dvec3, 3>& triangle) {
  const auto& [a, b, c] = triangle;
  if (light.directional) {
    const glm::dvec3 d = glm::normalize(light.direction);
    return std::min({glm::dot(a, d), glm::dot(b, d), glm::dot(c, d)});
  }
  // The closest point: the light's projection onto the plane when it falls
  // inside the triangle, else the closest point of an edge.
  const glm::dvec3 p = light.position;
  const glm::dvec3 normal = glm::cross(b - a, c - a);
  const double area2 = glm::dot(normal, normal);
  if (area2 > 0.0) {
    const glm::dvec3 q = p - glm::dot(p - a, normal) / area2 * normal;
    const double u = glm::dot(glm::cross(c - b, q - b), normal), v = glm::dot(glm::cross(a - c, q - c), normal),
                 w = glm::dot(glm::cross(b - a, q - a), normal);
    if (u >= 0.0 && v >= 0.0 && w >= 0.0) return glm::length(p - q);
  }
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

double neededReach(const ExtrusionLight& light, double nearest, double farthest, double marginWorld) {
  farthest = std::max(farthest, nearest);
  if (light.directional) return (farthest - nearest) * kReachMargin + marginWorld;
  return (farthest * kReachMargin + marginWorld) / nearest;
}

// ---- Caster culling -----------------------------------------------------------------

void renderCasterCullingMap(RenderContext& context, const Scene& scene, const Light& light, VolumeMode mode,
                            LightDepthMap& map) {
  const std::vector<DrawItem> items = makeDrawList(scene);
  raster::RenderState state;  // depth test LESS with writes, no offset
  state.depth.testEnabled = true;
  // Front faces seen from the light are the ones facing it.
  state.cull.enabled = mode == VolumeMode::Triangles;
  renderLightDepthMap(context, items, fitLightView(scene, light, kCasterMapSize), kCasterMapSize, state, false, map);
}

bool whollyInShadow(const LightDepthMap& map, const ExtrusionLight& light, const std::array<glm::dvec3, 3>& triangle,
                    double marginWorld) {
  glm::dvec2 lo(INFINITY), hi(-INFINITY);
  double nearest = INFINITY;
  for (const glm::dvec3& v : triangle) {
    const glm::dvec3 towardsLight =
        light.directional ? -glm::normalize(light.direction) : glm::normalize(light.position - v);
    const std::optional<MapPoint> moved = toMap(map.view, map.size, glm::vec3(v + marginWorld * towardsLight));
    const std::optional<MapPoint> point = toMap(map.view, map.size, glm::vec3(v));
    if (!moved || !point) return false;
    lo = glm::min(lo, glm::dvec2(point->x, point->y));
    hi = glm::max(hi, glm::dvec2(point->x, point->y));
    nearest = std::min(nearest, double(moved->depth));
  }
  // The footprint's texels and one more around them (texel depths are
  // their centres'): each must hold a surface in front.
  const int last = map.size - 1;
  const int x0 = std::max(int(std::floor(lo.x)) - 1, 0), y0 = std::max(int(std::floor(lo.y)) - 1, 0);
  const int x1 = std::min(int(std::floor(hi.x)) + 1, last), y1 = std::min(int(std::floor(hi.y)) + 1, last);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (!(double(map.depthAt(x, y)) < nearest)) return false;
  return true;
}

// ---- Per mesh -----------------------------------------------------------------------

namespace {

std::array<glm::dvec3, 3> cornersOf(const WeldedMesh& mesh, const std::array<uint32_t, 3>& tri) {
  return {glm::dvec3(mesh.positions[tri[0]]), glm::dvec3(mesh.positions[tri[1]]), glm::dvec3(mesh.positions[tri[2]])};
}

// What the tests found for one volume triangle, and the reach it needs if kept.
struct TriangleNeed {
  bool selfShadowed = false, inShadow = false, noReceiver = false;
  double reach = kInfiniteReach;
};

TriangleNeed needOf(const std::array<glm::dvec3, 3>& corners, const ExtrusionLight& light, const CullOptions& options) {
  const bool mayRemove = options.mode != VolumeMode::Silhouette;
  TriangleNeed need;
  need.inShadow =
      mayRemove && options.casterMap && whollyInShadow(*options.casterMap, light, corners, options.marginWorld);
  if (!options.receivers) return need;
  const std::optional<double> farthest = options.receivers->farthestBehind(corners);
  const double nearest = nearestDepth(light, corners);
  if (!farthest || (!light.directional && !(nearest > 0.0))) return need;  // no footprint: infinite
  // No receiver at or beyond its nearest point (with the margin): it
  // shadows nothing visible.
  need.noReceiver = mayRemove && *farthest + options.marginWorld < nearest;
  need.reach = neededReach(light, nearest, *farthest, options.marginWorld);
  return need;
}

// Which verdicts remove a triangle.
struct Removal {
  bool selfShadowed = false, inShadow = false, noReceiver = false;
  bool removesInShadow(const TriangleNeed& need) const {
    return (selfShadowed && need.selfShadowed) || (inShadow && need.inShadow);
  }
  bool removes(const TriangleNeed& need) const { return removesInShadow(need) || (noReceiver && need.noReceiver); }
};

// Whether the mesh is closed and oriented outwards: every directed edge
// once, its reverse once, and a positive signed volume. Then a ray from an
// away-facing triangle towards the light runs into the mesh and leaves it
// through a light-facing triangle: the away-facing ones are wholly in the
// mesh's own shadow (the ring next to the silhouette too, which the map's
// texels cannot tell from the lit side).
bool closedOutwards(const WeldedMesh& mesh) {
  std::unordered_map<uint64_t, int> uses;
  double volume6 = 0.0;
  for (const auto& tri : mesh.triangles) {
    for (size_t k = 0; k < 3; ++k) ++uses[(uint64_t(tri[k]) << 32) | tri[(k + 1) % 3]];
    const auto [a, b, c] = cornersOf(mesh, tri);
    volume6 += glm::dot(a, glm::cross(b, c));
  }
  for (const auto& [edge, count] : uses) {
    const auto reverse = uses.find((edge << 32) | (edge >> 32));
    if (count != 1 || reverse == uses.end() || reverse->second != 1) return false;
  }
  return volume6 > 0.0;
}

WeldedMesh without(const WeldedMesh& mesh, std::span<const TriangleNeed> needs, const Removal& removal) {
  WeldedMesh kept;
  kept.positions = mesh.positions;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (removal.removes(needs[t])) continue;
    kept.triangles.push_back(mesh.triangles[t]);
    kept.sourceTriangle.push_back(mesh.sourceTriangle[t]);
  }
  return kept;
}

int64_t quadsToDraw(const WeldedMesh& mesh, const ExtrusionLight& light) {
  int64_t total = 0;
  for (const SideQuad& quad : sideQuads(mesh, triangleFacings(mesh, light), VolumeMode::General))
    total += quad.multiplicity;
  return total;
}

// The removal that leaves the fewest quads. Triangles volumes: every
// removal (each triangle has its own quads). General volumes: removing part
// of a surface cuts it open, and every cut edge whose counter was 0 gets a
// quad (a closed mesh's back culled by the map but for a ring next to the
// silhouette gains a quad on every edge of the ring), so each combination
// of the verdicts is tried on the whole mesh and the one with the fewest
// quads wins, ties to the later, larger removal (fewer caps).
Removal bestRemoval(const WeldedMesh& mesh, const ExtrusionLight& light, std::span<const TriangleNeed> needs,
                    VolumeMode mode) {
  if (mode != VolumeMode::General) return {true, true, true};
  Removal best;
  int64_t fewest = quadsToDraw(mesh, light);
  for (int bits = 1; bits < 8; ++bits) {
    const Removal removal{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0};
    const int64_t quads = quadsToDraw(without(mesh, needs, removal), light);
    if (quads <= fewest) best = removal, fewest = quads;
  }
  return best;
}

}  // namespace

CulledMesh cullAndClamp(const WeldedMesh& mesh, const ExtrusionLight& light, const CullOptions& options,
                        CullCounts& counts) {
  CulledMesh result;
  result.reach.assign(mesh.positions.size(), kInfiniteReach);
  if (options.eye && volumesContaining(mesh, light, options.mode, *options.eye) > 0) {
    result.mesh = mesh;  // the eye correction counts this mesh's infinite volumes
    return result;
  }
  // Each volume triangle's verdicts and need (other triangles: none).
  const std::vector<Facing> facings = triangleFacings(mesh, light);
  std::vector<TriangleNeed> needs(mesh.triangles.size());
  std::vector<bool> makesVolume(mesh.triangles.size(), false);
  const bool selfShadowing =
      options.casterMap && options.mode == VolumeMode::General && closedOutwards(mesh);
  for (const uint32_t t : volumeTriangles(mesh, facings, options.mode)) {
    makesVolume[t] = true;
    needs[t] = needOf(cornersOf(mesh, mesh.triangles[t]), light, options);
    needs[t].selfShadowed = selfShadowing && facings[t] == Facing::Away;
  }
  const bool anyRemovable = std::any_of(needs.begin(), needs.end(), [](const TriangleNeed& n) {
    return n.selfShadowed || n.inShadow || n.noReceiver;
  });
  const Removal removal = anyRemovable ? bestRemoval(mesh, light, needs, options.mode) : Removal{};
  result.mesh = without(mesh, needs, removal);

  // Every vertex takes the largest reach its kept volume triangles need
  // (none: -1, left at infinity, as no quad or cap uses it).
  std::vector<double> reach(mesh.positions.size(), -1.0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!makesVolume[t]) continue;
    if (removal.removes(needs[t])) {
      const bool inShadow = removal.removesInShadow(needs[t]);
      counts.inShadow += inShadow;
      counts.noReceiver += !inShadow;
      continue;
    }
    for (const uint32_t v : mesh.triangles[t]) reach[v] = std::max(reach[v], needs[t].reach);
  }
  for (size_t v = 0; v < reach.size(); ++v) {
    if (reach[v] < 0.0 || !std::isfinite(reach[v])) continue;  // unused, or at infinity
    result.reach[v] = reach[v];
    ++counts.clampedVertices;
  }
  return result;
}

}  // namespace sl::volumes
