// cube-shadow-map: omnidirectional shadows for point lights, the lecture's
// "6 SM (cube map)" (Shadow Maps vs Shadow Volumes): six 90-degree
// perspective depth maps around the light, read the way GL reads a cube map
// (OpenGL 4.5 spec §8.13 "Cube Map Texture Selection", Table 8.19).
//
// Passes:
//   1. Per point light: six depth-only passes, one per face in GL order
//      (+X, -X, +Y, -Y, +Z, -Z), each size x size, drawn by the project's
//      rasterizer with the slope-scaled polygon offset. A face's clip
//      coordinates of r = p - light are Table 8.19's own: (sc, tc, depth,
//      |ma|), so the face's window x is s * size and its window y (GL: up)
//      t * size; the rasterizer keeps row 0 at the top, so texel row
//      (1 - t) * size. Near plane: half the light's distance to the scene's
//      box, at least 1e-3 of the box's half diagonal; far plane: the box's
//      farthest corner.
//   2. The camera's G-buffer. Each visible point is moved along its face
//      normal (normal offset) and towards the light (constant bias); the
//      face is chosen by the major axis of (moved point - light) exactly as
//      GL chooses it (ties: x before y before z), s and t come from the
//      table, so every direction has exactly one face and one texel and
//      there is no seam; the point is lit when its depth is at most that
//      texel's (nearest texel, as shadow-map).
//   Directional and spot lights have no cube: they take shadow-map's path
//   (techniques/light_depth_map.h: one 2D map fitted to the scene, an
//   orthographic box or the spot's cone, same size and biases).
// Parameters (units):
//   size            side of each face (and of a 2D map), texels (default 1024)
//   constant_bias   world units towards the light (default 0.02)
//   slope_bias      GL polygon offset factor of the light passes (default 1.5)
//   offset_units    GL polygon offset units, depth-resolution steps (default 2)
//   normal_offset   texels of the face at the receiver's distance: a face
//                   spans 2 |ma| at major-axis distance |ma|, so one texel is
//                   2 |ma| / size world units there (measured across the
//                   face plane, chosen by the unmoved point) (default 0)
// Frame::shadowCaster: the mesh that wrote the texel that shadows the point.
// Expected artifacts: shadow-map's (acne with too little bias,
// peter-panning with too much, aliasing along edges), with texels growing
// with distance from the light and by up to sqrt(3) towards a face's
// corners; no seams and no false light outside a frustum.
#pragma once

#include <array>

#include "techniques/light_depth_map.h"
#include "techniques/technique.h"

namespace sl {

// GL_TEXTURE_CUBE_MAP_POSITIVE_X + face.
enum class CubeFace : int { PositiveX = 0, NegativeX, PositiveY, NegativeY, PositiveZ, NegativeZ };
inline constexpr int kCubeFaceCount = 6;

// Where a direction r (from the cube's centre) reads the cube map: GL's
// face by the major axis, and s, t in [0, 1] of Table 8.19:
// s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2. majorAxis = |ma|;
// 0 for r = 0 (no face: the caller must not look up).
struct CubeCoordinates {
  CubeFace face = CubeFace::PositiveX;
  float s = 0.5f, t = 0.5f;
  float majorAxis = 0.0f;
};
CubeCoordinates cubeCoordinates(const glm::vec3& r);

// The six faces' depth maps around one point light.
struct CubeDepthMap {
  glm::vec3 lightWorld{0.0f};
  std::array<LightDepthMap, kCubeFaceCount> faces;
};

// A face's view from the light: clip = (sc, tc, z, |ma|) of r = p - light,
// z the GL perspective depth of |ma| between the planes. texelWorldSize is
// that of unit distance (2 / size).
LightView cubeFaceView(const glm::vec3& lightWorld, CubeFace face, float nearPlane, float farPlane, int size);

// Renders the six faces of `light` with `state` (memory reused).
void renderCubeDepthMap(RenderContext& context, std::span<const DrawItem> items, const Scene& scene,
                        const Light& light, int size, const raster::RenderState& state, bool recordCasters,
                        CubeDepthMap& cube);

// The test of one receiver (world position, face normal) against the cube.
ShadowSample cubeShadowTest(const CubeDepthMap& cube, const Light& light, const glm::vec3& pWorld,
                            const glm::vec3& normal, const DepthBias& bias);

class CubeShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "cube-shadow-map"; }
  std::string_view summary() const override {
    return "six-face depth cube per point light, GL cube-map face selection; 2D map for other lights";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
