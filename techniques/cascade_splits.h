// The pure mathematics of cascaded shadow maps (cascaded-shadow-map): where
// the camera's view frustum is split, which cascade shades a view depth and
// how two overlapping cascades are blended, the bounding sphere of one slice
// of the frustum, and the light-space box fitted to it.
//
// Sources: Zhang, Sun, Xu, Lo, "Parallel-Split Shadow Maps for Large-scale
// Virtual Environments" (VRCIA 2006), for the split schemes; the lecture
// ("Cascaded Shadow Maps": aligned maps allow reuse between frames) and
// Valient, "Stable Cascaded Shadow Maps" (ShaderX6, 2008), for the
// rotation-stable sphere fit and the texel snapping.
//
// View depth is the distance along the camera's viewing axis (minus view
// space z), in world units.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace sl {

inline constexpr int kMaxCascades = 8;

// ---- Split schemes ----------------------------------------------------------

// With n the near plane, f the maximum distance, N cascades and i in [0, N]:
//   uniform      C_i = n + (f - n) i / N
//   logarithmic  C_i = n (f / n)^(i / N)
//   practical    C_i = lambda C_log,i + (1 - lambda) C_uni,i   (Zhang et al. 2006)
enum class SplitScheme { Uniform, Logarithmic, Practical };

// "uniform", "logarithmic" or "practical"; InputError otherwise.
SplitScheme parseSplitScheme(std::string_view text);

// The N + 1 split distances (view depths): C_0 = nearView, C_N = maxView
// exactly, increasing. Needs 0 < nearView < maxView, 1 <= N <= kMaxCascades,
// lambda in [0, 1] (read by the practical scheme only).
std::vector<float> splitDistances(SplitScheme scheme, int cascades, float nearView, float maxView, float lambda);

// ---- Cascade selection and blending -----------------------------------------

// Which cascades shade a view depth. `first` is the cascade whose slice
// [C_i, C_i+1) holds the depth (-1 beyond the maximum distance: no cascade,
// lit; depths before C_0 count as cascade 0). In the last `blendFraction` of
// a slice (but the last one's), the next cascade is mixed in linearly:
// secondWeight rises from 0 at the start of the zone to 1 at C_i+1, and
// visibility = (1 - w) * v_first + w * v_second. Outside a zone second = -1.
struct CascadeChoice {
  int first = -1;
  int second = -1;
  float secondWeight = 0.0f;
};
CascadeChoice chooseCascade(std::span<const float> splits, float viewDepth, float blendFraction);

// The view-depth range cascade c must cover: its slice, extended back over
// the previous slice's blend zone (where c is mixed in).
struct DepthRange {
  float nearView = 0.0f, farView = 0.0f;
};
DepthRange cascadeCoverage(std::span<const float> splits, int cascade, float blendFraction);

// ---- Fitting --------------------------------------------------------------

// The smallest sphere holding the slice [nearView, farView] of a symmetric
// perspective frustum: its centre lies on the viewing axis at centreDepth.
// Both depend only on the slice and the field of view, not on the camera's
// orientation, so the fitted box keeps its size when the camera turns.
struct SliceSphere {
  float centreDepth = 0.0f;
  float radius = 0.0f;
};
SliceSphere sliceBoundingSphere(float tanHalfFovY, float aspect, float nearView, float farView);

// The eight corners of that slice in world space (near then far; for tests
// and for the tight fit).
std::vector<glm::vec3> sliceCorners(const glm::mat4& worldFromView, float tanHalfFovY, float aspect, float nearView,
                                    float farView);

// A fixed orthonormal frame for a directional light: view space of an eye at
// the world origin looking along `direction` (unit). Light-space x and y are
// the map's axes; z = -(distance along the light).
glm::mat4 lightFromWorldBasis(const glm::vec3& direction);

// An orthographic box in light space: x in [centre.x - halfX, centre.x +
// halfX], likewise y, and depth along the light in [nearLight, farLight].
// texelWorldSize is the larger side of one texel.
struct LightBox {
  glm::vec2 centre{0.0f};
  float halfX = 0.0f, halfY = 0.0f;
  float nearLight = 0.0f, farLight = 0.0f;
  float texelWorldSize = 0.0f;
  glm::mat4 clipFromWorld{1.0f};
};

// The stable fit: a square of side 2 r + one texel around the sphere's
// centre (texel = 2 r / (size - 1)), whose centre is rounded to a whole
// number of texels in light space, so that the texel grid stays fixed in the
// world while the camera moves; rounding moves it by half a texel at most,
// which the extra texel absorbs.
LightBox fitStableBox(const glm::mat4& lightFromWorld, const glm::vec3& centreWorld, float radius, int size,
                      float nearLight, float farLight);

// A rectangle in light space (x, y).
struct LightRect {
  glm::vec2 lo{0.0f}, hi{0.0f};
  glm::vec2 extent() const { return hi - lo; }
};
LightRect lightRect(const glm::mat4& lightFromWorld, std::span<const glm::vec3> pointsWorld);
// The common part of two rectangles; `b` when they do not meet.
LightRect intersectRects(const LightRect& a, const LightRect& b);

// A box exactly over the rectangle, no snapping: the plain tight fit when
// the rectangle is that of a slice's corners (its size and position follow
// the camera: the edges shimmer), or a fixed box over the whole scene.
LightBox fitRectBox(const glm::mat4& lightFromWorld, const LightRect& rect, int size, float nearLight, float farLight);

}  // namespace sl
