#include "techniques/reflections/cube_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sl {

namespace {

// GL 4.5 Table 8.19: per face, the major axis direction and the directions
// sc and tc are read along (sc = -rz on +X means s grows towards -Z).
constexpr std::array<CubeFaceAxes, kCubeFaceCount> kFaceAxes{{
    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},   // +X: sc = -rz, tc = -ry, ma = rx
    {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},   // -X: sc = +rz, tc = -ry, ma = rx
    {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},     // +Y: sc = +rx, tc = +rz, ma = ry
    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},   // -Y: sc = +rx, tc = -rz, ma = ry
    {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},    // +Z: sc = +rx, tc = -ry, ma = rz
    {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},  // -Z: sc = -rx, tc = -ry, ma = rz
}};

int texelIndex(float coordinate, int size) { return std::clamp(int(std::floor(coordinate * float(size))), 0, size - 1); }

bool isPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

// One level down: every texel the mean of the 2x2 texels it covers.
std::vector<glm::vec3> boxDownsample(const std::vector<glm::vec3>& face, int size) {
  const int half = size / 2;
  std::vector<glm::vec3> smaller(size_t(half) * size_t(half));
  for (int j = 0; j < half; ++j) {
    for (int i = 0; i < half; ++i) {
      const size_t row0 = 2 * size_t(j) * size_t(size), row1 = row0 + size_t(size);
      const size_t i0 = 2 * size_t(i), i1 = i0 + 1;
      smaller[size_t(j) * size_t(half) + size_t(i)] =
          0.25f * (face[row0 + i0] + face[row0 + i1] + face[row1 + i0] + face[row1 + i1]);
    }
  }
  return smaller;
}

}  // namespace

const CubeFaceAxes& cubeFaceAxes(int face) { return kFaceAxes[size_t(face)]; }

CubeFaceCoords selectCubeFace(const glm::vec3& direction) {
  // Major axis: X on ties with Y or Z, Y on a tie with Z; -0 counts as +.
  const glm::vec3 a = glm::abs(direction);
  int face = 0;
  if (a.x >= a.y && a.x >= a.z) {
    face = direction.x < 0.0f ? 1 : 0;
  } else if (a.y >= a.z) {
    face = direction.y < 0.0f ? 3 : 2;
  } else {
    face = direction.z < 0.0f ? 5 : 4;
  }
  const CubeFaceAxes& axes = kFaceAxes[size_t(face)];
  const float ma = glm::dot(direction, axes.major);  // |ma| > 0 unless direction is 0
  const float sc = glm::dot(direction, axes.sDirection), tc = glm::dot(direction, axes.tDirection);
  CubeFaceCoords coords;
  coords.face = face;
  if (ma > 0.0f) {
    coords.s = 0.5f * (sc / ma + 1.0f);
    coords.t = 0.5f * (tc / ma + 1.0f);
  }
  return coords;
}

glm::vec3 cubeFaceDirection(int face, float s, float t) {
  const CubeFaceAxes& axes = kFaceAxes[size_t(face)];
  return axes.major + (2.0f * s - 1.0f) * axes.sDirection + (2.0f * t - 1.0f) * axes.tDirection;
}

CubeMap::CubeMap(int size, std::array<std::vector<glm::vec3>, kCubeFaceCount> faces) {
  if (!isPowerOfTwo(size)) throw std::invalid_argument("cube map size must be a power of two");
  for (const auto& face : faces) {
    if (face.size() != size_t(size) * size_t(size)) throw std::invalid_argument("cube map face of the wrong size");
  }
  levels_.push_back({size, std::move(faces)});
  // The mip chain: box-filtered 2x2 down to 1x1.
  while (levels_.back().size > 1) {
    const Level& above = levels_.back();
    Level next;
    next.size = above.size / 2;
    for (int f = 0; f < kCubeFaceCount; ++f) next.faces[size_t(f)] = boxDownsample(above.faces[size_t(f)], above.size);
    levels_.push_back(std::move(next));
  }
}

const glm::vec3& CubeMap::texel(int level, int face, int i, int j) const {
  const Level& l = levels_[size_t(level)];
  return l.faces[size_t(face)][size_t(j) * size_t(l.size) + size_t(i)];
}

glm::vec3 CubeMap::acrossEdge(int level, int face, int i, int j) const {
  // The direction a quarter texel beyond the edge, along the texel's row or
  // column centre, selects the adjacent face; its nearest texel there is the
  // one that shares the edge (a quarter texel keeps clear of both the
  // adjacent face's next texel and the along-edge texel boundaries).
  const int size = levels_[size_t(level)].size;
  const float beyond = 0.25f / float(size);
  const auto coordinate = [&](int index) {
    if (index < 0) return -beyond;
    if (index >= size) return 1.0f + beyond;
    return (float(index) + 0.5f) / float(size);
  };
  const CubeFaceCoords there = selectCubeFace(cubeFaceDirection(face, coordinate(i), coordinate(j)));
  return texel(level, there.face, texelIndex(there.s, size), texelIndex(there.t, size));
}

glm::vec3 CubeMap::seamlessTexel(int level, int face, int i, int j) const {
  const int size = levels_[size_t(level)].size;
  const bool iInside = i >= 0 && i < size, jInside = j >= 0 && j < size;
  if (iInside && jInside) return texel(level, face, i, j);
  if (iInside || jInside) return acrossEdge(level, face, i, j);
  // A corner: the mean of the three texels that meet there (§8.13.1), the
  // face's own corner texel and its two neighbours across the edges.
  const int iClamped = std::clamp(i, 0, size - 1), jClamped = std::clamp(j, 0, size - 1);
  return (texel(level, face, iClamped, jClamped) + acrossEdge(level, face, i, jClamped) +
          acrossEdge(level, face, iClamped, j)) /
         3.0f;
}

glm::vec3 CubeMap::sampleLevel(const glm::vec3& direction, int level) const {
  // Bilinear weights around the sample (§8.14.2), texel centres at half-integers.
  const int size = levels_[size_t(level)].size;
  const CubeFaceCoords coords = selectCubeFace(direction);
  const float u = coords.s * float(size) - 0.5f, v = coords.t * float(size) - 0.5f;
  const float iFloor = std::floor(u), jFloor = std::floor(v);
  const float alpha = u - iFloor, beta = v - jFloor;
  const int i0 = int(iFloor), j0 = int(jFloor);
  const glm::vec3 bottom = (1.0f - alpha) * seamlessTexel(level, coords.face, i0, j0) +
                           alpha * seamlessTexel(level, coords.face, i0 + 1, j0);
  const glm::vec3 top = (1.0f - alpha) * seamlessTexel(level, coords.face, i0, j0 + 1) +
                        alpha * seamlessTexel(level, coords.face, i0 + 1, j0 + 1);
  return (1.0f - beta) * bottom + beta * top;
}

glm::vec3 CubeMap::sampleLod(const glm::vec3& direction, float lod, float minLod) const {
  // The lecture's lod = max(min_lod, lod_level), and no coarser than 1x1;
  // a NaN lod (a zero footprint computed badly) falls back to min_lod.
  const float clamped = std::clamp(std::isnan(lod) ? minLod : std::max(minLod, lod), 0.0f, float(maxLevel()));
  const int fine = int(std::floor(clamped));
  const float fraction = clamped - float(fine);
  if (fraction == 0.0f || fine == maxLevel()) return sampleLevel(direction, fine);
  return (1.0f - fraction) * sampleLevel(direction, fine) + fraction * sampleLevel(direction, fine + 1);
}

float CubeMap::footprintLod(const glm::vec3& direction, float angle) const {
  if (!(angle > 0.0f)) return -std::numeric_limits<float>::infinity();
  const CubeFaceCoords coords = selectCubeFace(direction);
  const float sc = 2.0f * coords.s - 1.0f, tc = 2.0f * coords.t - 1.0f;
  const float texelAngle = (2.0f / float(size())) / std::pow(1.0f + sc * sc + tc * tc, 0.75f);
  return std::log2(angle / texelAngle);
}

Camera cubeFaceCamera(const glm::vec3& probeWorld, int face, float nearPlane) {
  const CubeFaceAxes& axes = kFaceAxes[size_t(face)];
  Camera camera;
  camera.eye = probeWorld;
  camera.target = probeWorld + axes.major;
  camera.up = axes.tDirection;
  camera.fovYDegrees = 90.0f;
  camera.nearPlane = nearPlane;
  camera.farPlane = std::numeric_limits<float>::infinity();
  camera.source = "cube-face";
  return camera;
}

CubeMap renderCubeMap(RenderContext& context, const FrameRequest& request, const Technique& technique,
                      const ParameterSet& parameters, const glm::vec3& probeWorld, int size, float nearPlane) {
  std::array<std::vector<glm::vec3>, kCubeFaceCount> faces;
  FrameRequest faceRequest = request;
  faceRequest.width = faceRequest.height = size;
  faceRequest.recordShadowCasters = false;
  faceRequest.recordStencilFill = false;
  faceRequest.clipPlane = ClipPlane(0.0f);
  // The faces keep framebuffers of their own (another size than the
  // camera's), restored even when a render throws.
  struct RolePrefix {
    FramebufferPool& pool;
    std::string previous;
    ~RolePrefix() { pool.setRolePrefix(previous); }
  } scope{context.framebuffers, context.framebuffers.setRolePrefix("")};
  context.framebuffers.setRolePrefix(scope.previous + "cube-face/");
  Frame view;
  for (int f = 0; f < kCubeFaceCount; ++f) {
    faceRequest.camera = cubeFaceCamera(probeWorld, f, nearPlane);
    technique.render(context, faceRequest, parameters, view);
    // Image row r is texel row size - 1 - r (cubeFaceCamera); copied before
    // the next render reuses the framebuffers.
    std::vector<glm::vec3>& face = faces[size_t(f)];
    face.resize(size_t(size) * size_t(size));
    for (int r = 0; r < size; ++r) {
      const size_t imageRow = size_t(r) * size_t(size), texelRow = size_t(size - 1 - r) * size_t(size);
      for (int i = 0; i < size; ++i) face[texelRow + size_t(i)] = glm::vec3(view.color[imageRow + size_t(i)]);
    }
  }
  return CubeMap(size, std::move(faces));
}

}  // namespace sl
