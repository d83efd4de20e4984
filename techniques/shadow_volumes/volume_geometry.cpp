#include "techniques/shadow_volumes/volume_geometry.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <string>
#include <unordered_map>

#include "pipeline/errors.h"

namespace sl::volumes {

VolumeMode volumeModeFromName(std::string_view name) {
  if (name == "triangles") return VolumeMode::Triangles;
  if (name == "silhouette") return VolumeMode::Silhouette;
  if (name == "general") return VolumeMode::General;
  throw InputError("shadow-volume: volume must be 'triangles', 'silhouette' or 'general', not '" + std::string(name) +
                   "'");
}

ExtrusionLight extrusionLightOf(const Light& light) {
  ExtrusionLight result;
  result.directional = light.type == Light::Type::Directional;
  result.position = glm::dvec3(light.position);
  result.direction = glm::dvec3(light.direction);
  return result;
}

// ---- Welding ---------------------------------------------------------------------

namespace {

struct PositionKey {
  uint32_t bits[3];
  bool operator==(const PositionKey&) const = default;
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the three words
    for (uint32_t word : k.bits) h = (h ^ word) * 1099511628211ull;
    return size_t(h);
  }
};

PositionKey keyOf(const glm::vec3& p) {
  PositionKey key;
  // +0 and -0 are the same point: adding 0.0f turns -0 into +0.
  for (int i = 0; i < 3; ++i) key.bits[i] = std::bit_cast<uint32_t>(p[i] + 0.0f);
  return key;
}

}  // namespace

WeldedMesh weldMesh(std::span<const glm::vec3> positions, std::span<const uint32_t> indices) {
  WeldedMesh mesh;
  std::unordered_map<PositionKey, uint32_t, PositionHash> idOf;
  std::vector<uint32_t> weldedOf(positions.size(), UINT32_MAX);
  auto welded = [&](uint32_t index) {
    if (weldedOf[index] != UINT32_MAX) return weldedOf[index];
    const auto [it, added] = idOf.try_emplace(keyOf(positions[index]), uint32_t(mesh.positions.size()));
    if (added) mesh.positions.push_back(positions[index]);
    return weldedOf[index] = it->second;
  };
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::array<uint32_t, 3> tri{welded(indices[t]), welded(indices[t + 1]), welded(indices[t + 2])};
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) continue;
    mesh.triangles.push_back(tri);
    mesh.sourceTriangle.push_back(uint32_t(t / 3));
  }
  return mesh;
}

// ---- Facing ----------------------------------------------------------------------

namespace {

glm::dvec3 pointOf(const WeldedMesh& mesh, uint32_t v) { return glm::dvec3(mesh.positions[v]); }

Facing facingOf(const WeldedMesh& mesh, const std::array<uint32_t, 3>& tri, const ExtrusionLight& light) {
  const glm::dvec3 a = pointOf(mesh, tri[0]), b = pointOf(mesh, tri[1]), c = pointOf(mesh, tri[2]);
  const glm::dvec3 normal = glm::cross(b - a, c - a);
  const glm::dvec3 towardsLight = light.directional ? -light.direction : light.position - a;
  const double side = glm::dot(normal, towardsLight);
  return side > 0.0 ? Facing::Light : side < 0.0 ? Facing::Away : Facing::EdgeOn;
}

// The triangle in the order that faces the light.
std::array<uint32_t, 3> facingLight(const std::array<uint32_t, 3>& tri, Facing facing) {
  return facing == Facing::Away ? std::array<uint32_t, 3>{tri[0], tri[2], tri[1]} : tri;
}

}  // namespace

std::vector<Facing> triangleFacings(const WeldedMesh& mesh, const ExtrusionLight& light) {
  std::vector<Facing> facings(mesh.triangles.size());
  for (size_t t = 0; t < facings.size(); ++t) facings[t] = facingOf(mesh, mesh.triangles[t], light);
  return facings;
}

std::vector<uint32_t> volumeTriangles(const WeldedMesh& mesh, std::span<const Facing> facings, VolumeMode mode) {
  std::vector<uint32_t> result;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const bool makesVolume = mode == VolumeMode::General ? facings[t] != Facing::EdgeOn : facings[t] == Facing::Light;
    if (makesVolume) result.push_back(uint32_t(t));
  }
  return result;
}

// ---- Side quads ------------------------------------------------------------------

namespace {

// Edges keyed by their welded ends (lower id first), in first-use order.
class EdgeTable {
 public:
  // The edge's slot, and whether (from, to) runs in its chosen direction.
  std::pair<size_t, bool> find(uint32_t from, uint32_t to) {
    const uint32_t lo = std::min(from, to), hi = std::max(from, to);
    const auto [it, added] = slotOf_.try_emplace((uint64_t(lo) << 32) | hi, ends_.size());
    if (added) ends_.push_back({lo, hi});
    return {it->second, from == lo};
  }
  size_t size() const { return ends_.size(); }
  std::array<uint32_t, 2> ends(size_t slot) const { return ends_[slot]; }

 private:
  std::unordered_map<uint64_t, size_t> slotOf_;
  std::vector<std::array<uint32_t, 2>> ends_;
};

std::vector<SideQuad> everyLightFacingEdge(const WeldedMesh& mesh, std::span<const Facing> facings) {
  std::vector<SideQuad> quads;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (facings[t] != Facing::Light) continue;
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) quads.push_back({tri[k], tri[(k + 1) % 3], 1});
  }
  return quads;
}

// Edges with exactly one light-facing triangle, oriented by it: on a closed
// two-manifold mesh the edges between a lit and an unlit face. An open edge
// of a lit triangle counts (its missing neighbour is taken as unlit); an
// edge of several lit triangles makes no quad.
std::vector<SideQuad> silhouetteEdges(const WeldedMesh& mesh, std::span<const Facing> facings) {
  EdgeTable table;
  struct Use {
    int lightFacing = 0;
    SideQuad asLit;  // the edge as its light-facing triangle runs it
  };
  std::vector<Use> uses;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const size_t slot = table.find(tri[k], tri[(k + 1) % 3]).first;
      if (slot == uses.size()) uses.emplace_back();
      if (facings[t] != Facing::Light) continue;
      ++uses[slot].lightFacing;
      uses[slot].asLit = {tri[k], tri[(k + 1) % 3], 1};
    }
  }
  std::vector<SideQuad> quads;
  for (const Use& use : uses)
    if (use.lightFacing == 1) quads.push_back(use.asLit);
  return quads;
}

// Bergeron's counters: each triangle made to face the light adds +1 to the
// edges it runs in their chosen direction and -1 to the others.
std::vector<SideQuad> countedEdges(const WeldedMesh& mesh, std::span<const Facing> facings) {
  EdgeTable table;
  std::vector<int> counter;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (facings[t] == Facing::EdgeOn) continue;
    const auto tri = facingLight(mesh.triangles[t], facings[t]);
    for (int k = 0; k < 3; ++k) {
      const auto [slot, forward] = table.find(tri[k], tri[(k + 1) % 3]);
      if (slot == counter.size()) counter.push_back(0);
      counter[slot] += forward ? 1 : -1;
    }
  }
  std::vector<SideQuad> quads;
  for (size_t slot = 0; slot < table.size(); ++slot) {
    if (counter[slot] == 0) continue;
    const auto [lo, hi] = table.ends(slot);
    quads.push_back(counter[slot] > 0 ? SideQuad{lo, hi, counter[slot]} : SideQuad{hi, lo, -counter[slot]});
  }
  return quads;
}

}  // namespace

std::vector<SideQuad> sideQuads(const WeldedMesh& mesh, std::span<const Facing> facings, VolumeMode mode) {
  switch (mode) {
    case VolumeMode::Triangles: return everyLightFacingEdge(mesh, facings);
    case VolumeMode::Silhouette: return silhouetteEdges(mesh, facings);
    case VolumeMode::General: return countedEdges(mesh, facings);
  }
  return {};
}

// ---- Drawable geometry -----------------------------------------------------------

namespace {

// Appends the mesh's vertices and their extrusions; returns the index of
// the first finite vertex and of the first extruded one. With `reach`, a
// directional light's vertex at infinity is followed by every vertex's
// finite extrusion (used where its reach is finite).
std::pair<uint32_t, uint32_t> appendVertices(const WeldedMesh& mesh, const ExtrusionLight& light,
                                             std::span<const double> reach, std::vector<glm::vec4>& vertices) {
  const uint32_t first = uint32_t(vertices.size());
  for (const glm::vec3& p : mesh.positions) vertices.emplace_back(p, 1.0f);
  const uint32_t extruded = uint32_t(vertices.size());
  if (light.directional) vertices.emplace_back(glm::vec3(light.direction), 0.0f);
  if (light.directional && reach.empty()) return {first, extruded};
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::dvec3 p(mesh.positions[v]);
    const bool finite = !reach.empty() && std::isfinite(reach[v]);
    if (light.directional) {
      vertices.emplace_back(glm::vec3(p + (finite ? reach[v] : 0.0) * light.direction), 1.0f);
    } else if (finite) {
      vertices.emplace_back(glm::vec3(light.position + reach[v] * (p - light.position)), 1.0f);
    } else {
      vertices.emplace_back(glm::vec3(p - light.position), 0.0f);
    }
  }
  return {first, extruded};
}

// Appends triangle (a, b, c) unless two of its indices are equal (a
// directional light's quad or cap at infinity degenerates so).
bool appendTriangle(std::vector<uint32_t>& indices, uint32_t a, uint32_t b, uint32_t c) {
  if (a == b || b == c || c == a) return false;
  indices.insert(indices.end(), {a, b, c});
  return true;
}

}  // namespace

void appendVolume(const WeldedMesh& mesh, int32_t meshId, const ExtrusionLight& light, VolumeMode mode, Caps caps,
                  VolumeGeometry& geometry, std::span<const double> reach) {
  const std::vector<Facing> facings = triangleFacings(mesh, light);
  const auto [first, extruded] = appendVertices(mesh, light, reach, geometry.vertices);
  auto finite = [&reach](uint32_t v) { return !reach.empty() && std::isfinite(reach[v]); };
  // A directional light's extrusions to infinity are all one vertex.
  auto far = [&, extruded = extruded](uint32_t v) {
    if (!light.directional) return extruded + v;
    return finite(v) ? extruded + 1 + v : extruded;
  };

  // Side quads (a, a', b', b): outward seen from outside; a directional
  // light's quad at infinity is the one triangle (a, a', b).
  for (const SideQuad& quad : sideQuads(mesh, facings, mode)) {
    const uint32_t a = first + quad.from, b = first + quad.to;
    const int copies = geometry.repeatMultiples ? quad.multiplicity : 1;
    for (int k = 0; k < copies; ++k) {
      appendTriangle(geometry.sides, a, far(quad.from), far(quad.to));
      appendTriangle(geometry.sides, a, far(quad.to), b);
    }
    if (!geometry.repeatMultiples) geometry.sideSteps.resize(geometry.sides.size() / 3, quad.multiplicity);
    geometry.sideQuadCount += quad.multiplicity;
  }
  if (caps == Caps::None) return;

  // Light caps: the triangles facing the light; dark caps: their
  // extrusions, reversed (a directional light's dark cap at infinity is a
  // point: left out).
  for (const uint32_t t : volumeTriangles(mesh, facings, mode)) {
    const auto tri = facingLight(mesh.triangles[t], facings[t]);
    geometry.caps.insert(geometry.caps.end(), {first + tri[0], first + tri[1], first + tri[2]});
    geometry.capSource.push_back({meshId, int32_t(mesh.sourceTriangle[t])});
    const bool dark = caps == Caps::LightAndDark ||
                      (caps == Caps::LightAndFiniteDark && (finite(tri[0]) || finite(tri[1]) || finite(tri[2])));
    if (dark && appendTriangle(geometry.caps, far(tri[0]), far(tri[2]), far(tri[1]))) {
      geometry.capSource.push_back({-2, -2});
    }
  }
}

// ---- Eye correction --------------------------------------------------------------

namespace {

// Moller-Trumbore: whether origin + t dir meets the triangle for t in (0, tMax).
bool segmentCrosses(const glm::dvec3& origin, const glm::dvec3& dir, double tMax, const glm::dvec3& a,
                    const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 pv = glm::cross(dir, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0.0) return false;
  const glm::dvec3 s = origin - a;
  const double u = glm::dot(s, pv) / det;
  if (u < 0.0 || u > 1.0) return false;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(dir, q) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = glm::dot(e2, q) / det;
  return t > 0.0 && t < tMax;
}

}  // namespace

int volumesContaining(const WeldedMesh& mesh, const ExtrusionLight& light, VolumeMode mode, const glm::dvec3& p) {
  const std::vector<Facing> facings = triangleFacings(mesh, light);
  const glm::dvec3 dir = light.directional ? -light.direction : light.position - p;
  const double tMax = light.directional ? INFINITY : 1.0;
  int count = 0;
  for (const uint32_t t : volumeTriangles(mesh, facings, mode)) {
    const auto& tri = mesh.triangles[t];
    count += segmentCrosses(p, dir, tMax, pointOf(mesh, tri[0]), pointOf(mesh, tri[1]), pointOf(mesh, tri[2]));
  }
  return count;
}

// ---- Which volumes may reach the near plane ---------------------------------------

namespace {

struct Plane {
  glm::dvec3 normal;  // outward: inside where dot(normal, x) + offset <= 0
  double offset = 0.0;
};

// The plane through `point` with this normal, turned so `inside` is inside.
Plane planeFacingAway(const glm::dvec3& normal, const glm::dvec3& point, const glm::dvec3& inside) {
  Plane plane{normal, -glm::dot(normal, point)};
  if (glm::dot(plane.normal, inside) + plane.offset > 0.0) plane = {-plane.normal, -plane.offset};
  return plane;
}

// Whether the whole box lies strictly outside the plane.
bool boxOutside(const Plane& plane, const glm::dvec3& lo, const glm::dvec3& hi) {
  glm::dvec3 nearest;
  for (int i = 0; i < 3; ++i) nearest[i] = plane.normal[i] > 0.0 ? lo[i] : hi[i];
  return glm::dot(plane.normal, nearest) + plane.offset > 0.0;
}

}  // namespace

bool volumeMayReachRectangle(const glm::dvec3& lo, const glm::dvec3& hi, const ExtrusionLight& light,
                             const std::array<glm::dvec3, 4>& corners) {
  const glm::dvec3 centre = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  const glm::dvec3 towardsLight = light.directional ? -light.direction : light.position - centre;
  // A point inside the hull, off the rectangle's plane.
  const glm::dvec3 inside = light.directional ? centre + 1e-3 * glm::length(corners[2] - corners[0]) * towardsLight
                                              : 0.5 * (centre + light.position);
  const glm::dvec3 baseNormal = glm::cross(corners[1] - corners[0], corners[2] - corners[0]);
  if (glm::dot(baseNormal, towardsLight) == 0.0) return true;  // the light is in the rectangle's plane
  std::array<Plane, 5> planes;
  planes[0] = planeFacingAway(baseNormal, corners[0], inside);
  for (size_t i = 0; i < 4; ++i) {
    const glm::dvec3& a = corners[i];
    const glm::dvec3& b = corners[(i + 1) % 4];
    const glm::dvec3 normal =
        light.directional ? glm::cross(b - a, towardsLight) : glm::cross(a - light.position, b - light.position);
    if (glm::dot(normal, normal) == 0.0) return true;
    planes[i + 1] = planeFacingAway(normal, a, inside);
  }
  for (const Plane& plane : planes)
    if (boxOutside(plane, lo, hi)) return false;
  // The box's own face planes: the hull's extent along each axis (to
  // infinity towards a directional light).
  for (int axis = 0; axis < 3; ++axis) {
    double hullLo = INFINITY, hullHi = -INFINITY;
    for (const glm::dvec3& c : corners) {
      hullLo = std::min(hullLo, c[axis]);
      hullHi = std::max(hullHi, c[axis]);
    }
    if (light.directional) {
      if (towardsLight[axis] > 0.0) hullHi = INFINITY;
      if (towardsLight[axis] < 0.0) hullLo = -INFINITY;
    } else {
      hullLo = std::min(hullLo, light.position[axis]);
      hullHi = std::max(hullHi, light.position[axis]);
    }
    if (hullHi < lo[axis] || hullLo > hi[axis]) return false;
  }
  return true;
}

}  // namespace sl::volumes
