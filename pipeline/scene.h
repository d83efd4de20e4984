// The scene as plain data: what a technique draws, independent of tinygltf.
//
// Conventions (glTF 2.0 §3.4): right-handed, +Y up, metres, radians in files
// (degrees only in Camera::fovYDegrees). Geometry is baked into WORLD space:
// one MeshInstance per (node, primitive) pair, so a mesh used by three nodes
// gives three instances. Front faces are counter-clockwise seen from the
// side their normal points to, in every instance (the loader undoes the
// winding flip of mirroring transforms, glTF 2.0 §3.7.4).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sl {

/// glTF 2.0 §3.9 metallic-roughness material, the parts a shadow renderer
/// uses. Defaults are the glTF defaults (§3.9.6 default material).
struct Material {
  enum class AlphaMode { Opaque, Mask, Blend };  // §3.9.4

  std::string name;
  glm::vec4 baseColorFactor{1.0f};  ///< linear RGBA multiplier; default white
  int baseColorTexture = -1;        ///< index into Scene::textures, -1 = none
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;  ///< Mask only: alpha >= cutoff is opaque
  bool doubleSided = false;  ///< false = back faces culled (§3.9.5)
  float metallicFactor = 1.0f;
  float roughnessFactor = 1.0f;
};

/// A decoded texture. Row 0 is the top row; texture coordinate (0, 0) is the
/// upper-left corner of the image (glTF 2.0 §3.8.3).
struct Texture {
  int width = 0;
  int height = 0;
  /// width * height RGBA texels, row-major from the top. For base colour the
  /// RGB channels are decoded from sRGB to linear (§3.9.2); alpha is linear.
  std::vector<glm::vec4> texelsLinear;

  /// Bilinear filter with REPEAT wrapping in both directions (the glTF
  /// default sampler, §3.8.2), texel centres at half-integers. Returns white
  /// for an empty texture, as §3.9.2 prescribes for "no texture".
  glm::vec4 sample(glm::vec2 uv) const;
  const glm::vec4& texel(int x, int y) const { return texelsLinear[size_t(y) * size_t(width) + size_t(x)]; }
};

/// One glTF primitive as drawn by one node, in world space.
struct MeshInstance {
  std::string name;                  ///< node name, else mesh name, else "mesh<i>"
  int nodeIndex = -1;                ///< glTF node, -1 for built-in geometry
  int meshIndex = -1;                ///< glTF mesh, -1 for built-in geometry
  int primitiveIndex = -1;           ///< primitive within the glTF mesh
  int materialIndex = -1;            ///< index into Scene::materials, -1 = default material
  std::vector<glm::vec3> positions;  ///< world space, all finite
  std::vector<glm::vec3> normals;    ///< world space, unit length, one per position
  std::vector<glm::vec2> texcoords;  ///< TEXCOORD_0, empty if the primitive has none
  std::vector<uint32_t> indices;     ///< triangle list; 0..n-1 for non-indexed input
  bool hasFlatNormals = false;       ///< normals computed per triangle (un-indexed vertices)
  /// With flat normals: the primitive's own indexed positions and triangle
  /// list, the same triangles in the same order with each position once,
  /// for the passes that read positions alone. Empty otherwise.
  std::vector<glm::vec3> sharedPositions;
  std::vector<uint32_t> sharedIndices;
  glm::vec3 boundsMin{0.0f};         ///< world-space box over the vertices used by triangles
  glm::vec3 boundsMax{0.0f};

  size_t triangleCount() const { return indices.size() / 3; }
  /// What a pass that reads positions alone (a depth-only pass) draws: the
  /// same triangles as positions and indices, over the shared positions
  /// where the loader kept them (un-indexed for flat normals, zdm2's arena
  /// has 2.5 vertices per position, each shaded once per vertex).
  struct PositionStream {
    std::span<const glm::vec3> positions;
    std::span<const uint32_t> indices;
  };
  PositionStream positionStream() const {
    if (sharedPositions.empty()) return {positions, indices};
    return {sharedPositions, sharedIndices};
  }
  void updateBounds();
};

/// A pinhole camera. View space is OpenGL's: the camera looks down -Z with
/// +Y up (glTF 2.0 §3.10.2).
struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 1.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovYDegrees = 45.0f;                                ///< full vertical field of view
  float nearPlane = 0.1f;                                   ///< > 0, world units
  float farPlane = std::numeric_limits<float>::infinity();  ///< +inf = infinite projection
  std::string source = "default";                           ///< "gltf:<name>", "default" or "cli"

  glm::mat4 viewFromWorld() const;
  /// OpenGL clip space: right-handed view, clip z in [-1, 1] (glm "RH_NO").
  /// Infinite far plane when farPlane is +inf (glTF 2.0 §3.10.3.2).
  glm::mat4 clipFromView(float aspect) const;
};

/// A KHR_lights_punctual light. Units follow the extension: intensity in
/// candela for point and spot lights, lux for directional lights.
struct Light {
  enum class Type { Point, Spot, Directional };

  Type type = Type::Point;
  glm::vec3 position{0.0f};                ///< world space; unused for Directional
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  ///< the way the light travels, unit length
  glm::vec3 color{1.0f};                   ///< linear RGB
  float intensity = 1.0f;
  float range = std::numeric_limits<float>::infinity();  ///< world units; inf = no cut-off
  float innerConeAngle = 0.0f;                           ///< Spot only, radians from the axis
  float outerConeAngle = glm::quarter_pi<float>();       ///< Spot only, radians from the axis
  std::string name;
};

struct Scene {
  std::vector<MeshInstance> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Camera> cameras;
  std::vector<Light> lights;
  glm::vec3 boundsMin{0.0f};  ///< world-space box over all meshes
  glm::vec3 boundsMax{0.0f};
  /// Notes for the user, one line each, e.g. "no light in scene: placed default sun".
  std::vector<std::string> log;

  size_t triangleCount() const;
  /// First instance with this name, or nullptr.
  const MeshInstance* findMesh(std::string_view name) const;
  /// The instance's material, or the glTF default material (§3.9.6) for -1.
  const Material& materialOf(const MeshInstance& mesh) const;
  /// Recomputes every instance's bounds and the scene bounds.
  void updateBounds();
};

}  // namespace sl
