// A cube map as OpenGL 4.5 samples one: six square faces of linear RGB with
// a full mip chain, face selection by the major axis of a direction (GL 4.5
// §8.13, Table 8.19), seamless bilinear filtering across face edges
// (GL_TEXTURE_CUBE_MAP_SEAMLESS, §8.13.1), trilinear filtering between mip
// levels with the level clamped below by a minimum LOD (GL_TEXTURE_MIN_LOD;
// the lecture's `lod = max(min_lod, lod_level); textureLod(tex, uv, lod)`),
// and the rendering of one from a probe point with any technique.
//
// Conventions:
// - Faces in GL order +X, -X, +Y, -Y, +Z, -Z (face index 0..5).
// - A face's texel (i, j) is stored at j * size + i; i grows with s and j
//   with t, (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2) as in
//   §8.13; texel centres at half-integers (i + 0.5) / size.
// - Ties between axes of equal magnitude (implementation-dependent in GL):
//   X wins over Y and Z, Y over Z; a zero component counts as positive.
// - Mip level k has size >> k texels a side, each texel the box-filtered
//   mean of the 2x2 texels below it; the size must be a power of two.
#pragma once

#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/render_context.h"
#include "pipeline/scene.h"
#include "techniques/technique.h"

namespace sl {

inline constexpr int kCubeFaceCount = 6;

// The axes of one face (Table 8.19): the major axis it is selected by and
// the world directions in which sc and tc grow.
struct CubeFaceAxes {
  glm::vec3 major;
  glm::vec3 sDirection;
  glm::vec3 tDirection;
};
const CubeFaceAxes& cubeFaceAxes(int face);

// The face a direction selects and its texture coordinates in [0, 1].
struct CubeFaceCoords {
  int face = 0;
  float s = 0.5f, t = 0.5f;
};
CubeFaceCoords selectCubeFace(const glm::vec3& direction);
// The direction (not normalized) through (s, t) of a face; s and t may lie
// outside [0, 1] (the face's plane extended).
glm::vec3 cubeFaceDirection(int face, float s, float t);

class CubeMap {
 public:
  // Level 0 from six faces of size x size texels (size a power of two),
  // then the mip chain down to 1 x 1.
  CubeMap(int size, std::array<std::vector<glm::vec3>, kCubeFaceCount> faces);

  int size(int level = 0) const { return levels_[size_t(level)].size; }
  int levelCount() const { return int(levels_.size()); }
  int maxLevel() const { return levelCount() - 1; }
  const glm::vec3& texel(int level, int face, int i, int j) const;

  // Bilinear at one level, seamless across faces.
  glm::vec3 sampleLevel(const glm::vec3& direction, int level) const;
  // Trilinear at lod clamped to [minLod, maxLevel()].
  glm::vec3 sampleLod(const glm::vec3& direction, float lod, float minLod = 0.0f) const;
  // The LOD at which one texel of the level spans `angle` radians around
  // `direction`: log2(angle / texel angle at level 0), the texel angle being
  // the square root of level-0 texel's solid angle there ((2 / size)^2 /
  // (1 + sc^2 + tc^2)^(3/2), sc and tc over |ma|): 2 / size at a face's
  // centre. -infinity for angle 0.
  float footprintLod(const glm::vec3& direction, float angle) const;

 private:
  struct Level {
    int size = 0;
    std::array<std::vector<glm::vec3>, kCubeFaceCount> faces;
  };
  // A texel index that may lie one texel beyond the face's edges: the texel
  // itself, the adjacent face's edge texel, or at a corner the mean of the
  // three texels meeting there (§8.13.1).
  glm::vec3 seamlessTexel(int level, int face, int i, int j) const;
  glm::vec3 acrossEdge(int level, int face, int i, int j) const;

  std::vector<Level> levels_;
};

// The camera that renders a face: at the probe, looking along the face's
// major axis, 90 degrees square, up along the face's t direction. Its image
// row r (row 0 at the top) is the face's texel row j = size - 1 - r and its
// column the texel column i: a right-handed lookAt camera with that up has
// its x axis along the face's s direction (Table 8.19 is left-handed with
// t down, which the row order undoes).
Camera cubeFaceCamera(const glm::vec3& probeWorld, int face, float nearPlane);

// Six renders of `technique` (any shadow technique, with its own shadows)
// from the probe, one per face, each size x size, lit by the request's
// lights, then the mip chain.
CubeMap renderCubeMap(RenderContext& context, const FrameRequest& request, const Technique& technique,
                      const ParameterSet& parameters, const glm::vec3& probeWorld, int size, float nearPlane);

}  // namespace sl
