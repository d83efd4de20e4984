// environment-map and parallax-cube-map: which pixels reflect, how close a
// curved mirror comes to the ray-traced reflection with the probe at its
// centre, the planar mirror's smear and its parallax correction against
// planar-reflection, the box intersection, and parameter errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "box_room_scene.h"
#include "pipeline/default_scene.h"
#include "pipeline/errors.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/reflections/parallax_cube_map.h"
#include "technique_test_util.h"

namespace sl {
namespace {

Frame renderWith(const Scene& scene, std::string_view name, const std::vector<std::string>& sets, int width = 160,
                 int height = 90) {
  const Technique* technique = findTechnique(name);
  EXPECT_NE(technique, nullptr) << name;
  RenderContext context({2, 32});
  return technique->render(context, test::smallRequest(scene, width, height), technique->parse(sets));
}

int meshIdOf(const Scene& scene, std::string_view name) {
  const MeshInstance* mesh = scene.findMesh(name);
  return mesh ? int(mesh - scene.meshes.data()) : -1;
}

void expectReflectionExactlyOnMirrors(const Frame& frame, const std::vector<int>& mirrorIds) {
  ASSERT_EQ(frame.reflection.size(), frame.meshId.size());
  size_t mirrorPixels = 0;
  for (size_t p = 0; p < frame.meshId.size(); ++p) {
    const bool mirror = std::find(mirrorIds.begin(), mirrorIds.end(), frame.meshId[p]) != mirrorIds.end();
    mirrorPixels += mirror;
    ASSERT_EQ(frame.reflection[p].w, mirror ? 1.0f : 0.0f) << "pixel " << p;
  }
  EXPECT_GT(mirrorPixels, 100u);
  EXPECT_EQ(frame.reflectionDepth, 1);
}

TEST(EnvironmentMap, ReflectsExactlyOnTheMirrorsOfTheMirrorScene) {
  const Scene scene = makeMirrorScene();
  const std::vector<int> mirrors{meshIdOf(scene, "mirror_floor"), meshIdOf(scene, "mirror_wall")};
  for (const char* name : {"environment-map", "parallax-cube-map"}) {
    const Frame frame = renderWith(scene, name, {"size=32"});
    expectReflectionExactlyOnMirrors(frame, mirrors);
    EXPECT_EQ(std::vector<int>(frame.mirrorMeshes.begin(), frame.mirrorMeshes.end()), mirrors) << name;
  }
  // A curved mirror is accepted (planar-reflection refuses it).
  const Frame sphere = renderWith(scene, "environment-map", {"size=32", "mirror=sphere"});
  expectReflectionExactlyOnMirrors(sphere, {meshIdOf(scene, "sphere")});
}

TEST(EnvironmentMap, SameBytesForAnyThreadCount) {
  const Scene scene = makeMirrorScene();
  test::expectSameForAnyThreadCount(scene, "environment-map", {"size=32"});
  test::expectSameForAnyThreadCount(scene, "parallax-cube-map", {"size=32", "mirror=sphere"});
}

// How far a point on wall `wall` of the box room lies from the wall's edges
// and from its marker (world units, along the wall's axes).
float clearanceOnWall(const test::BoxRoom& room, int wall, const glm::vec3& pWorld) {
  const int axis = wall / 2;
  const glm::vec3 half = 0.5f * (room.boxMax - room.boxMin);
  const glm::vec3 fromCentre = pWorld - 0.5f * (room.boxMin + room.boxMax);
  float clearance = std::numeric_limits<float>::infinity();
  float fromMarker = 0.0f;
  for (const int inPlane : {(axis + 1) % 3, (axis + 2) % 3}) {
    clearance = std::min(clearance, half[inPlane] - std::abs(fromCentre[inPlane]));
    fromMarker = std::max(fromMarker, std::abs(fromCentre[inPlane] - 1.5f) - 0.25f);
  }
  return std::min(clearance, fromMarker);
}

// The wall of the box room that the ray from origin along direction leaves
// it through, and where.
std::pair<int, glm::vec3> wallHit(const test::BoxRoom& room, const glm::vec3& origin, const glm::vec3& direction) {
  float tExit = std::numeric_limits<float>::infinity();
  int wall = -1;
  for (int axis = 0; axis < 3; ++axis) {
    if (direction[axis] == 0.0f) continue;
    const bool positive = direction[axis] > 0.0f;
    const float t = ((positive ? room.boxMax : room.boxMin)[axis] - origin[axis]) / direction[axis];
    if (t < tExit) {
      tExit = t;
      wall = 2 * axis + (positive ? 0 : 1);
    }
  }
  return {wall, origin + tExit * direction};
}

// Whether the pixel and its four neighbours show the same facet (face
// normal; the sphere's quads are planar, two triangles each): with
// face normals a facet's edge turns the reflected direction by twice the
// facets' angle (22 degrees here), and the footprint LOD there (as a GL
// sampler's from its derivatives) blurs several walls together.
bool insideOneFacet(const Frame& frame, size_t p) {
  const size_t width = size_t(frame.width), x = p % width;
  for (const size_t q : {x > 0 ? p - 1 : p, x + 1 < width ? p + 1 : p, p >= width ? p - width : p, p + width})
    if (q >= frame.normal.size() || glm::dot(glm::vec3(frame.normal[q]), glm::vec3(frame.normal[p])) < 0.99999f)
      return false;
  return true;
}

// With the probe at the mirror sphere's centre the cube map is exact for
// the pixels whose reflected ray, moved to start at the probe, still meets
// the same wall (the parallax is up to the sphere's radius, 0.8): there the
// wall a pixel reflects (told by its chromaticity) must be the wall the
// ground truth's mirror ray hits, wherever both hits lie clear of the
// wall's edges and marker by more than the blur of the mip level the
// sphere's footprint selects (level 2 of 64: a texel of 16 is ~0.3 at 3
// away, two of them for bilinear and trilinear), inside one facet.
// normal=face: the truth reflects about the face normal too.
TEST(EnvironmentMap, CurvedMirrorWithTheProbeAtItsCentreMatchesRayTracedWalls) {
  const test::BoxRoom room(test::RoomMirror::Sphere);
  const Frame frame =
      renderWith(room.scene, "environment-map",
                 {"size=64", "shadows=unshadowed", "normal=face", "mirror_opacity=0", "probe=0,2,0"}, 160, 120);
  truth::TruthOptions options;
  options.reflections = true;
  options.crossings = false;
  const truth::TruthFrame truth =
      truth::GroundTruth(room.scene).compute(frame, room.scene.cameras.front(), room.scene.lights, options);
  constexpr float kBlur = 0.6f;
  size_t mirrorPixels = 0, clearPixels = 0, matching = 0, matchingAll = 0;
  for (size_t p = 0; p < frame.reflection.size(); ++p) {
    if (frame.reflection[p].w != 1.0f || truth.primaryMismatch[p]) continue;
    const int hitMesh = int(truth.reflectionHit[p].w);
    if (hitMesh < 0 || hitMesh > 5) continue;  // a marker or nothing
    const int seen = test::BoxRoom::wallOfColor(glm::vec3(frame.reflection[p]));
    ++mirrorPixels;
    matchingAll += seen == hitMesh;
    const glm::vec3 pWorld(frame.position[p]), hitWorld(truth.reflectionHit[p]);
    const auto [probeWall, probeHit] = wallHit(room, room.centre, glm::normalize(hitWorld - pWorld));
    if (probeWall != hitMesh || clearanceOnWall(room, hitMesh, hitWorld) < kBlur ||
        clearanceOnWall(room, hitMesh, probeHit) < kBlur || !insideOneFacet(frame, p))
      continue;
    ++clearPixels;
    matching += seen == hitMesh;
  }
  // Measured: 355 clear pixels of 2034, all matching.
  ASSERT_GT(clearPixels, 200u);
  EXPECT_EQ(matching, clearPixels);
  // All of the sphere: measured 84% (the rest: parallax and blur at the
  // walls' edges, the markers and the facets' edges).
  EXPECT_GT(double(matchingAll) / double(mirrorPixels), 0.8);
}

// Mean |difference| of the reflection plane over the pixels both reflect.
double meanReflectionError(const Frame& frame, const Frame& reference) {
  double sum = 0.0;
  size_t count = 0;
  for (size_t p = 0; p < frame.reflection.size(); ++p) {
    if (frame.reflection[p].w != 1.0f || reference.reflection[p].w != 1.0f) continue;
    const glm::vec3 d = glm::abs(glm::vec3(frame.reflection[p]) - glm::vec3(reference.reflection[p]));
    sum += double(d.r + d.g + d.b) / 3.0;
    ++count;
  }
  EXPECT_GT(count, 1000u);
  return count ? sum / double(count) : 0.0;
}

// The mirror floor in the closed room, probe at the room's centre:
// planar-reflection (reflected camera) is exact. The plain environment map
// sees the walls from the probe, 2 above the floor, instead of from the
// floor: the smear. The box proxy equal to the room corrects it.
TEST(EnvironmentMap, ParallaxCorrectionFixesThePlanarMirrorsSmear) {
  const test::BoxRoom room(test::RoomMirror::Floor);
  const std::vector<std::string> common{"size=64", "shadows=unshadowed", "probe=0,2,0"};
  const Frame reference = renderWith(room.scene, "planar-reflection", {"method=camera", "shadows=unshadowed"});
  const Frame plain = renderWith(room.scene, "environment-map", common);
  std::vector<std::string> corrected = common;
  corrected.push_back("box=-4,0,-4,4,4,4");
  const Frame parallax = renderWith(room.scene, "parallax-cube-map", corrected);
  const double plainError = meanReflectionError(plain, reference);
  const double parallaxError = meanReflectionError(parallax, reference);
  // Measured: plain 0.235, parallax 0.0036 (bilinear and LOD blur only).
  EXPECT_GT(plainError, 0.1);
  EXPECT_LT(parallaxError, 0.1 * plainError);
  EXPECT_LT(parallaxError, 0.01);
}

// Variance of the reflection plane's mean color over the mirror pixels.
double reflectionVariance(const Frame& frame) {
  double sum = 0.0, sumSquares = 0.0;
  size_t count = 0;
  for (const glm::vec4& r : frame.reflection) {
    if (r.w != 1.0f) continue;
    const double v = double(r.r + r.g + r.b) / 3.0;
    sum += v;
    sumSquares += v * v;
    ++count;
  }
  EXPECT_GT(count, 1000u);
  const double mean = count ? sum / double(count) : 0.0;
  return count ? sumSquares / double(count) - mean * mean : 0.0;
}

// min_lod = 6 on faces of 64 samples the 1x1 level everywhere: the walls
// and markers are gone from the reflection, only the blend of six face
// means is left (the lecture's "clamp the minimum lod to the blur you need").
TEST(EnvironmentMap, MinLodBlursTheReflection) {
  const test::BoxRoom room(test::RoomMirror::Floor);
  const std::vector<std::string> common{"size=64", "shadows=unshadowed", "probe=0,2,0"};
  std::vector<std::string> blurred = common;
  blurred.push_back("min_lod=6");
  const double sharp = reflectionVariance(renderWith(room.scene, "environment-map", common));
  const double blur = reflectionVariance(renderWith(room.scene, "environment-map", blurred));
  // Measured: 0.0147 sharp, 0.00034 at min_lod 6.
  EXPECT_GT(sharp, 0.005);
  EXPECT_LT(blur, 0.1 * sharp);
}

TEST(ParallaxCubeMap, CorrectedDirectionPointsFromTheProbeToTheBoxExit) {
  const glm::vec3 boxMin(-4, 0, -4), boxMax(4, 4, 4), probe(0, 2, 0);
  // From (1, 0, 1) straight up: leaves through the ceiling at (1, 4, 1).
  EXPECT_EQ(parallaxCorrectedDirection({1, 0, 1}, {0, 1, 0}, probe, boxMin, boxMax), glm::vec3(1, 2, 1));
  // Along +x from (0, 1, 0): the wall x = 4 at (4, 1, 0).
  EXPECT_EQ(parallaxCorrectedDirection({0, 1, 0}, {1, 0, 0}, probe, boxMin, boxMax), glm::vec3(4, -1, 0));
  // Diagonal (0.6, 0.8, 0) from the floor's centre: the ceiling (t = 5)
  // before the wall (t = 6.67), at (3, 4, 0).
  const glm::vec3 d = parallaxCorrectedDirection({0, 0, 0}, {0.6f, 0.8f, 0}, probe, boxMin, boxMax);
  EXPECT_NEAR(d.x, 3.0f, 1e-5f);
  EXPECT_NEAR(d.y, 2.0f, 1e-5f);
  EXPECT_NEAR(d.z, 0.0f, 1e-5f);
  // Outside the box: the plain direction.
  EXPECT_EQ(parallaxCorrectedDirection({9, 1, 0}, {-1, 0, 0}, probe, boxMin, boxMax), glm::vec3(-1, 0, 0));
}

void expectInputErrorNaming(const Scene& scene, std::string_view technique, const std::string& set,
                            std::string_view name) {
  try {
    renderWith(scene, technique, {set}, 32, 18);
    ADD_FAILURE() << set << " was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
  }
}

TEST(EnvironmentMap, BadParametersAreInputErrorsNamingThem) {
  const Scene scene = makeMirrorScene();
  for (const char* technique : {"environment-map", "parallax-cube-map"}) {
    for (const char* size : {"size=0", "size=-4", "size=1.5", "size=48", "size=4096", "size=abc"})
      expectInputErrorNaming(scene, technique, size, "size");
    expectInputErrorNaming(scene, technique, "min_lod=-1", "min_lod");
    for (const char* probe : {"probe=1,2", "probe=1,2,3,4", "probe=a,b,c", "probe=1,,2", "probe=1,2,inf"})
      expectInputErrorNaming(scene, technique, probe, "probe");
    expectInputErrorNaming(scene, technique, "normal=smooth", "normal");
    expectInputErrorNaming(scene, technique, "shadows=planar-reflection", "shadows");
  }
  expectInputErrorNaming(scene, "parallax-cube-map", "box=1,2,3,4,5", "box");
  expectInputErrorNaming(scene, "parallax-cube-map", "box=0,0,0,1,-1,1", "box");
}

}  // namespace
}  // namespace sl
