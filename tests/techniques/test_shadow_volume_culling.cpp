// shadow-volume culling and clamping (volume_culling.h): the receiver grid
// and footprints on hand-made configurations, the caster map's test, the
// closedness of clamped volumes (finite and infinite vertices mixed), then
// the technique with cull and clamp against the Embree truth and the fill
// they save.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "open_meshes_scene.h"
#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "square_occluder_scene.h"
#include "technique_test_util.h"
#include "techniques/shadow_volumes/shadow_volume.h"
#include "techniques/shadow_volumes/volume_culling.h"

namespace sl {
namespace {

using volumes::VolumeMode;

volumes::ExtrusionLight sunDown() {
  volumes::ExtrusionLight sun;
  sun.directional = true;
  sun.direction = {0.0, -1.0, 0.0};
  return sun;
}

volumes::ExtrusionLight lampAt(const glm::dvec3& position) {
  volumes::ExtrusionLight lamp;
  lamp.position = position;
  return lamp;
}

// Receivers on the floor y = 0, x and z in [-5, 5], every 0.05.
std::vector<glm::vec4> floorReceivers() {
  std::vector<glm::vec4> points;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) points.emplace_back(-5.0f + 0.05f * float(i), 0.0f, -5.0f + 0.05f * float(j), 1.0f);
  return points;
}

const glm::dvec3 kSceneMin(-5.0, 0.0, -5.0), kSceneMax(5.0, 3.0, 5.0);
const double kMargin = volumes::kMarginOfSceneSize * glm::length(kSceneMax - kSceneMin);

// One triangle at height y over [x, x + 1] x [0, 1], facing up.
volumes::WeldedMesh triangleAt(float x, float y) {
  const std::vector<glm::vec3> positions{{x, y, 0.0f}, {x, y, 1.0f}, {x + 1.0f, y, 0.0f}};
  const std::vector<uint32_t> indices{0, 1, 2};
  return volumes::weldMesh(positions, indices);
}

std::array<glm::dvec3, 3> cornersOf(const volumes::WeldedMesh& mesh) {
  return {glm::dvec3(mesh.positions[0]), glm::dvec3(mesh.positions[1]), glm::dvec3(mesh.positions[2])};
}

volumes::CullOptions clampOptions(const volumes::ReceiverGrid& grid, VolumeMode mode = VolumeMode::General) {
  volumes::CullOptions options;
  options.mode = mode;
  options.receivers = &grid;
  options.marginWorld = kMargin;
  return options;
}

// ---- The receiver grid and footprints ---------------------------------------------

// Sun straight down, a triangle at y = 2 over the floor: the floor (depth
// 0) is the farthest receiver beyond it (depth -2), so its volume reaches
// 2 x 1.001 + margin down: it ends just below the floor.
TEST(ShadowVolumeCulling, DirectionalVolumeEndsJustBeyondTheFloor) {
  const volumes::ExtrusionLight sun = sunDown();
  const volumes::ReceiverGrid grid = volumes::receiverGridOf(sun, floorReceivers(), kSceneMin, kSceneMax);
  const volumes::WeldedMesh triangle = triangleAt(0.0f, 2.0f);
  EXPECT_EQ(grid.farthestBehind(cornersOf(triangle)), 0.0);
  EXPECT_DOUBLE_EQ(volumes::nearestDepth(sun, cornersOf(triangle)), -2.0);
  volumes::CullCounts counts;
  const volumes::CulledMesh clamped = volumes::cullAndClamp(triangle, sun, clampOptions(grid), counts);
  EXPECT_EQ(counts.clampedVertices, 3);
  EXPECT_EQ(counts.noReceiver + counts.inShadow, 0);
  ASSERT_EQ(clamped.mesh.triangles.size(), 1u);
  for (const double reach : clamped.reach) EXPECT_DOUBLE_EQ(reach, 2.0 * volumes::kReachMargin + kMargin);
  // The drawn dark cap: the triangle moved down by the reach, below the floor.
  volumes::VolumeGeometry geometry;
  volumes::appendVolume(clamped.mesh, 0, sun, VolumeMode::General, volumes::Caps::LightAndDark, geometry, clamped.reach);
  ASSERT_EQ(geometry.caps.size(), 6u);  // light cap and a finite dark cap
  for (size_t i = 3; i < 6; ++i) {
    const glm::vec4 v = geometry.vertices[geometry.caps[i]];
    EXPECT_EQ(v.w, 1.0f);
    EXPECT_LT(v.y, 0.0f);
    EXPECT_GT(v.y, -0.02f);
  }
}

// A lamp 4 above the floor, a triangle at y = 2 below it on the -y face:
// its footprint on the floor lies within x, z in [-1.125, 1.125] (its
// projection [-0.5, 1] x 2 over one cell more each side), so the farthest
// receiver is at most sqrt(16 + 2 x 2.25^2) away and the extruded vertices
// land just below the floor.
TEST(ShadowVolumeCulling, PointLightVolumeEndsJustBeyondTheFloor) {
  const volumes::ExtrusionLight lamp = lampAt({0.0, 4.0, 0.0});
  const volumes::ReceiverGrid grid = volumes::receiverGridOf(lamp, floorReceivers(), kSceneMin, kSceneMax);
  const volumes::WeldedMesh triangle = triangleAt(-0.5f, 2.0f);
  EXPECT_DOUBLE_EQ(volumes::nearestDepth(lamp, cornersOf(triangle)), 2.0);  // straight below the lamp
  const std::optional<double> farthest = grid.farthestBehind(cornersOf(triangle));
  ASSERT_TRUE(farthest.has_value());
  EXPECT_GE(*farthest, std::sqrt(16.0 + 0.25 + 1.0));  // the floor under its far corner
  EXPECT_LE(*farthest, std::sqrt(16.0 + 2.0 * 2.25 * 2.25));
  volumes::CullCounts counts;
  const volumes::CulledMesh clamped = volumes::cullAndClamp(triangle, lamp, clampOptions(grid), counts);
  EXPECT_EQ(counts.clampedVertices, 3);
  for (size_t v = 0; v < 3; ++v) {
    const glm::dvec3 end = lamp.position + clamped.reach[v] * (glm::dvec3(clamped.mesh.positions[v]) - lamp.position);
    // A vertex 2 below the lamp at scale s lands at 4 - 2 s = 4 - reach distance.
    EXPECT_NEAR(end.y, 4.0 - (*farthest * volumes::kReachMargin + kMargin), 1e-9) << v;
    EXPECT_LT(end.y, 0.0) << v;
  }
  // A triangle around the lamp's -x/-y edge of the cube spans two faces,
  // one touching the lamp has none: both keep infinite volumes.
  const std::array<glm::dvec3, 3> spanning{{{-0.5, 2.0, 0.0}, {-3.0, 3.5, 0.0}, {-0.5, 2.0, 1.0}}};
  EXPECT_FALSE(grid.farthestBehind(spanning).has_value());
  const std::vector<glm::vec3> touching{{0.0f, 4.0f, 0.0f}, {1.0f, 2.0f, 0.0f}, {0.0f, 2.0f, 1.0f}};
  const volumes::WeldedMesh touchingMesh = volumes::weldMesh(touching, std::vector<uint32_t>{0, 1, 2});
  const volumes::CulledMesh kept = volumes::cullAndClamp(touchingMesh, lamp, clampOptions(grid), counts);
  for (const double reach : kept.reach) EXPECT_EQ(reach, volumes::kInfiniteReach);
}

// Nothing beyond: a triangle beside the floor (its footprint empty) and one
// under it (the floor is nearer the sun) are culled; silhouette volumes
// keep them with the least reach (the margin).
TEST(ShadowVolumeCulling, TriangleWithNothingBeyondItIsCulled) {
  const volumes::ExtrusionLight sun = sunDown();
  const volumes::ReceiverGrid grid =
      volumes::receiverGridOf(sun, floorReceivers(), glm::dvec3(-5.0, -1.0, -5.0), glm::dvec3(12.0, 3.0, 5.0));
  for (const volumes::WeldedMesh& triangle : {triangleAt(10.0f, 1.0f), triangleAt(0.0f, -1.0f)}) {
    volumes::CullCounts counts;
    const volumes::CulledMesh culled = volumes::cullAndClamp(triangle, sun, clampOptions(grid), counts);
    EXPECT_EQ(counts.noReceiver, 1);
    EXPECT_TRUE(culled.mesh.triangles.empty());
    volumes::CullCounts silhouetteCounts;
    const volumes::CulledMesh kept =
        volumes::cullAndClamp(triangle, sun, clampOptions(grid, VolumeMode::Silhouette), silhouetteCounts);
    EXPECT_EQ(silhouetteCounts.noReceiver, 0);
    ASSERT_EQ(kept.mesh.triangles.size(), 1u);
    for (const double reach : kept.reach) EXPECT_DOUBLE_EQ(reach, kMargin);
  }
}

// A sun straight down on a floor, a 6 x 6 plate at y = 2 and a small
// triangle at y = 1 under the plate's middle: the small one is wholly in
// shadow in the caster map, the plate and the floor are not; a triangle
// reaching out from under the plate is not either.
TEST(ShadowVolumeCulling, TriangleBehindABiggerOccluderIsCulledByTheMap) {
  Scene scene;
  scene.materials.emplace_back();
  MeshInstance floor, plate;
  test::square_occluder_detail::addQuad(floor, {{{-5, 0, -5}, {5, 0, -5}, {5, 0, 5}, {-5, 0, 5}}}, {0, 1, 0});
  test::square_occluder_detail::addQuad(plate, {{{-3, 2, -3}, {3, 2, -3}, {3, 2, 3}, {-3, 2, 3}}}, {0, 1, 0});
  scene.meshes = {floor, plate};
  Light sun;
  sun.type = Light::Type::Directional;
  sun.direction = {0.0f, -1.0f, 0.0f};
  scene.lights = {sun};
  scene.updateBounds();
  RenderContext context({2, 32});
  LightDepthMap map;
  volumes::renderCasterCullingMap(context, scene, sun, VolumeMode::General, map);
  const volumes::ExtrusionLight light = volumes::extrusionLightOf(sun);
  const double margin = volumes::kMarginOfSceneSize * glm::length(glm::dvec3(scene.boundsMax - scene.boundsMin));
  EXPECT_TRUE(volumes::whollyInShadow(map, light, cornersOf(triangleAt(0.0f, 1.0f)), margin));
  EXPECT_FALSE(volumes::whollyInShadow(map, light, cornersOf(triangleAt(2.5f, 1.0f)), margin));  // reaches x = 3.5
  for (const MeshInstance* mesh : {&scene.meshes[0], &scene.meshes[1]}) {
    const volumes::WeldedMesh welded = volumes::weldMesh(mesh->positions, mesh->indices);
    for (const auto& tri : welded.triangles) {
      const std::array<glm::dvec3, 3> corners{glm::dvec3(welded.positions[tri[0]]), glm::dvec3(welded.positions[tri[1]]),
                                              glm::dvec3(welded.positions[tri[2]])};
      EXPECT_FALSE(volumes::whollyInShadow(map, light, corners, margin));
    }
  }
  // Through cullAndClamp: the small triangle is counted and removed.
  volumes::CullOptions options;
  options.casterMap = &map;
  options.marginWorld = margin;
  volumes::CullCounts counts;
  EXPECT_TRUE(volumes::cullAndClamp(triangleAt(0.0f, 1.0f), light, options, counts).mesh.triangles.empty());
  EXPECT_EQ(counts.inShadow, 1);
}

// A closed cube's away-facing half is wholly in its own shadow: general
// volumes lose it and keep the silhouette, each quad once (Bergeron's
// counter 2 becomes 1). Turned inside out, the cube is not culled so.
TEST(ShadowVolumeCulling, ClosedMeshLosesItsAwayFacingHalf) {
  Scene scene;
  scene.materials.emplace_back();
  MeshInstance cube;
  test::square_occluder_detail::addBox(cube, glm::vec3(0.0f), glm::vec3(1.0f));
  scene.meshes = {cube};
  Light sun;
  sun.type = Light::Type::Directional;
  sun.direction = glm::normalize(glm::vec3(-1.0f, -2.0f, -3.0f));
  scene.lights = {sun};
  scene.updateBounds();
  RenderContext context({2, 32});
  LightDepthMap map;
  volumes::renderCasterCullingMap(context, scene, sun, VolumeMode::General, map);
  volumes::CullOptions options;
  options.casterMap = &map;
  options.marginWorld = kMargin;
  const volumes::ExtrusionLight light = volumes::extrusionLightOf(sun);
  const volumes::WeldedMesh welded = volumes::weldMesh(cube.positions, cube.indices);
  volumes::CullCounts counts;
  const volumes::CulledMesh culled = volumes::cullAndClamp(welded, light, options, counts);
  EXPECT_EQ(counts.inShadow, 6);
  const auto quads = volumes::sideQuads(culled.mesh, volumes::triangleFacings(culled.mesh, light), VolumeMode::General);
  EXPECT_EQ(quads.size(), 6u);
  for (const volumes::SideQuad& q : quads) EXPECT_EQ(q.multiplicity, 1);
  // Inside out: every triangle reversed.
  volumes::WeldedMesh inverted = welded;
  for (auto& tri : inverted.triangles) std::swap(tri[1], tri[2]);
  volumes::CullCounts invertedCounts;
  EXPECT_EQ(volumes::cullAndClamp(inverted, light, options, invertedCounts).mesh.triangles.size(), 12u);
  EXPECT_EQ(invertedCounts.inShadow, 0);
}

// ---- Clamped volumes are closed ---------------------------------------------------

// Every directed edge of the sides and caps is matched by the reverse edge
// as often, and every side triangle lies in the plane of the light and its
// quad's edge (homogeneous vertices: a point at infinity is a direction).
void expectClosed(const volumes::VolumeGeometry& g, const volumes::ExtrusionLight& light, const std::string& what) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  auto addTriangles = [&](const std::vector<uint32_t>& indices) {
    for (size_t t = 0; t < indices.size(); t += 3)
      for (size_t k = 0; k < 3; ++k) ++directed[{indices[t + k], indices[t + (k + 1) % 3]}];
  };
  addTriangles(g.sides);
  addTriangles(g.caps);
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    EXPECT_EQ(count, reverse == directed.end() ? 0 : reverse->second) << what << ": edge " << edge.first << "-"
                                                                         << edge.second;
  }
  for (size_t t = 0; t < g.sides.size(); t += 3) {
    const glm::dvec4 a(g.vertices[g.sides[t]]), b(g.vertices[g.sides[t + 1]]), c(g.vertices[g.sides[t + 2]]);
    // The quad's original edge end is the first vertex; the plane through
    // it, the light and the triangle's other finite-or-infinite vertices.
    const glm::dvec3 base(a);
    auto along = [&](const glm::dvec4& v) { return v.w == 0.0 ? glm::dvec3(v) : glm::dvec3(v) - base; };
    const glm::dvec3 towardsLight = light.directional ? light.direction : light.position - base;
    const glm::dvec3 u = along(b), w = along(c);
    const double volume = glm::dot(glm::cross(u, w), towardsLight);
    EXPECT_LE(std::abs(volume), 1e-5 * glm::length(u) * glm::length(w) * glm::length(towardsLight) + 1e-12)
        << what << ": side triangle " << t / 3 << " leaves the plane of the light";
  }
}

TEST(ShadowVolumeCulling, ClampedVolumesAreClosed) {
  MeshInstance cube;
  test::square_occluder_detail::addBox(cube, glm::vec3(0.0f), glm::vec3(1.0f));
  const std::vector<std::pair<MeshInstance, std::vector<VolumeMode>>> meshes = {
      {cube, {VolumeMode::Triangles, VolumeMode::Silhouette, VolumeMode::General}},
      {test::fan({-60, 0, 150}), {VolumeMode::Triangles, VolumeMode::General}},  // open, non-manifold
  };
  volumes::ExtrusionLight sun;
  sun.directional = true;
  sun.direction = glm::normalize(glm::dvec3(-0.3, -1.0, -0.2));
  for (const volumes::ExtrusionLight& light : {sun, lampAt({2.0, 3.0, 2.5})}) {
    for (const auto& [mesh, modes] : meshes) {
      const volumes::WeldedMesh welded = volumes::weldMesh(mesh.positions, mesh.indices);
      // Reaches mixed: every third vertex at infinity, the others finite
      // (unequal: a directional reach in world units, a point light's scale).
      std::vector<double> reach(welded.positions.size());
      for (size_t v = 0; v < reach.size(); ++v) reach[v] = v % 3 == 0 ? volumes::kInfiniteReach : 2.0 + 0.5 * double(v);
      for (const VolumeMode mode : modes) {
        for (const std::vector<double>* r : std::array<const std::vector<double>*, 2>{&reach, nullptr}) {
          volumes::VolumeGeometry g;
          volumes::appendVolume(welded, 0, light, mode, volumes::Caps::LightAndDark, g,
                                r ? std::span<const double>(*r) : std::span<const double>());
          const std::string what = std::string(light.directional ? "sun " : "lamp ") +
                                   std::to_string(int(mode)) + (r ? " mixed" : " infinite");
          ASSERT_FALSE(g.sides.empty()) << what;
          expectClosed(g, light, what);
          if (!r) continue;
          // z-pass of clamped volumes: the finite dark caps only, still closed
          // at the finite vertices (the caps at infinity are never crossed).
          volumes::VolumeGeometry finiteCaps;
          volumes::appendVolume(welded, 0, light, mode, volumes::Caps::LightAndFiniteDark, finiteCaps, *r);
          EXPECT_LE(finiteCaps.caps.size(), g.caps.size()) << what;
        }
      }
    }
  }
}

// ---- The technique against the truth ----------------------------------------------

struct Rendered {
  report::ClassCounts counts;
  Frame frame;
  ShadowVolumeFill fill;
};

// Renders shadow-volume at 160 x 100 and classifies light `light` against
// the truth.
Rendered renderAndJudge(const Scene& scene, const std::vector<std::string>& sets, int light) {
  const Technique* technique = findTechnique("shadow-volume");
  const FrameRequest request = test::smallRequest(scene, 160, 100);
  RenderContext context({2, 32});
  Rendered rendered;
  rendered.fill = renderShadowVolumes(context, request, technique->parse(sets), rendered.frame);
  const truth::GroundTruth groundTruth(scene);
  const truth::TruthFrame truth = groundTruth.compute(rendered.frame, request.camera, request.lights, {});
  report::ClassifyOptions options;
  options.light = light;
  options.contactDistance = report::contactDistanceFor(scene);
  rendered.counts = report::classify(rendered.frame, truth, request.lights, options).counts;
  return rendered;
}

// test_shadow_volume.cpp's tolerance, for the same reason: a pixel whose
// shadow ray grazes a volume edge may be decided either way, at most 0.1 %
// of the judged pixels, all on a true shadow boundary.
constexpr double kEdgePixelShare = 0.001;

const std::vector<std::vector<std::string>> kCullings = {{"cull=1"}, {"clamp=1"}, {"cull=1", "clamp=1"}};

std::string joined(const std::vector<std::string>& sets) {
  std::string text;
  for (const std::string& s : sets) text += s + " ";
  return text;
}

// For each culling: against the truth as good as without (no false pixel
// away from a shadow boundary, aliasing within the edge share), and the
// same visibility as without but for at most the edge share of pixels.
void expectSameAnswers(const Scene& scene, const std::vector<std::string>& base, int lightCount = 1) {
  for (int light = 0; light < lightCount; ++light) {
    const Rendered plain = renderAndJudge(scene, base, light);
    for (const std::vector<std::string>& culling : kCullings) {
      std::vector<std::string> sets = base;
      sets.insert(sets.end(), culling.begin(), culling.end());
      const Rendered culled = renderAndJudge(scene, sets, light);
      const std::string what = joined(sets) + "light " + std::to_string(light);
      EXPECT_GT(culled.counts.counted, 1000) << what;
      EXPECT_EQ(culled.counts.bias(), 0) << what;
      EXPECT_LE(double(culled.counts.aliasing()), kEdgePixelShare * double(culled.counts.counted)) << what;
      int64_t differ = 0;
      const size_t lights = scene.lights.size();
      for (size_t p = 0; p < plain.frame.position.size(); ++p) {
        if (plain.frame.position[p].w <= 0.0f) continue;
        differ += plain.frame.visibility[p * lights + size_t(light)] != culled.frame.visibility[p * lights + size_t(light)];
      }
      EXPECT_LE(double(differ), kEdgePixelShare * double(culled.counts.counted)) << what;
    }
  }
}

TEST(ShadowVolumeCulling, SquareOccluderSameAnswers) {
  const test::SquareOccluderScene square;
  for (const char* counting : {"zpass", "zfail"}) {
    for (const char* volume : {"triangles", "silhouette", "general"}) {
      expectSameAnswers(square.scene, {std::string("counting=") + counting, std::string("volume=") + volume});
    }
  }
}

TEST(ShadowVolumeCulling, DefaultSceneSameAnswers) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  for (const char* counting : {"zpass", "zfail", "mixed"}) {
    expectSameAnswers(scene, {std::string("counting=") + counting}, 2);
  }
  expectSameAnswers(scene, {"counting=zfail", "multiplicity=add_k"}, 2);
}

TEST(ShadowVolumeCulling, OpenAndNonManifoldSceneSameAnswers) {
  const Scene scene = test::openAndNonManifoldScene();
  for (const char* counting : {"zpass", "zfail"}) expectSameAnswers(scene, {std::string("counting=") + counting});
}

// The square occluder under a lamp: cube faces, central footprints.
TEST(ShadowVolumeCulling, PointLightSameAnswers) {
  test::SquareOccluderScene square;
  Light lamp;
  lamp.type = Light::Type::Point;
  lamp.position = {-1.5f, 4.0f, -0.5f};
  square.scene.lights = {lamp};
  for (const char* counting : {"zpass", "zfail"}) expectSameAnswers(square.scene, {std::string("counting=") + counting});
}

// The eye under the square occluder, inside its volume: z-pass leaves that
// mesh whole, so the eye correction still counts it.
TEST(ShadowVolumeCulling, EyeInsideAVolumeSameAnswers) {
  test::SquareOccluderScene square;
  Camera& camera = square.scene.cameras.front();
  camera.eye = {0.0f, 0.5f, 0.0f};
  camera.target = {3.0f, 0.0f, 1.5f};
  expectSameAnswers(square.scene, {"counting=zpass"});
}

// ---- Fill ---------------------------------------------------------------------------

TEST(ShadowVolumeCulling, DefaultSceneFillFalls) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  auto fillOf = [&](const std::vector<std::string>& sets) {
    const Technique* technique = findTechnique("shadow-volume");
    const FrameRequest request = test::smallRequest(scene, 160, 100);
    RenderContext context({2, 32});
    Frame frame;
    return renderShadowVolumes(context, request, technique->parse(sets), frame);
  };
  const ShadowVolumeFill plain = fillOf({});
  std::printf("default scene, z-fail general, 160 x 100: sides %lld caps %lld\n", (long long)plain.sideFragments,
              (long long)plain.capFragments);
  for (const std::vector<std::string>& culling : kCullings) {
    const ShadowVolumeFill culled = fillOf(culling);
    std::printf("  %s: sides %lld caps %lld (culled in shadow %lld, no receiver %lld, clamped vertices %lld)\n",
                joined(culling).c_str(), (long long)culled.sideFragments, (long long)culled.capFragments,
                (long long)culled.culledInShadow, (long long)culled.culledNoReceiver,
                (long long)culled.clampedVertices);
    EXPECT_LT(culled.sideFragments + culled.capFragments, plain.sideFragments + plain.capFragments)
        << joined(culling);
    EXPECT_LT(culled.sideFragments, plain.sideFragments) << joined(culling);
  }
  const ShadowVolumeFill cull = fillOf({"cull=1"}), clamp = fillOf({"clamp=1"});
  EXPECT_GT(cull.culledInShadow, 0);
  EXPECT_EQ(cull.culledNoReceiver + cull.clampedVertices, 0);
  // Here no mesh has fewer quads without its no-receiver triangles (the cut
  // edges would get quads): clamping alone saves.
  EXPECT_EQ(clamp.culledNoReceiver, 0);
  EXPECT_GT(clamp.clampedVertices, 0);
  EXPECT_EQ(clamp.culledInShadow, 0);
}

// Silhouette volumes are never culled, only clamped.
TEST(ShadowVolumeCulling, SilhouetteVolumesAreOnlyClamped) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("shadow-volume");
  RenderContext context({2, 32});
  Frame frame;
  const ShadowVolumeFill fill = renderShadowVolumes(context, test::smallRequest(scene, 160, 100),
                                                    technique->parse({"volume=silhouette", "cull=1", "clamp=1"}), frame);
  EXPECT_EQ(fill.culledInShadow + fill.culledNoReceiver, 0);
  EXPECT_GT(fill.clampedVertices, 0);
}

TEST(ShadowVolumeCulling, IdenticalForEveryThreadCount) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  for (const char* counting : {"zpass", "zfail"})
    test::expectSameForAnyThreadCount(scene, "shadow-volume", {std::string("counting=") + counting, "cull=1", "clamp=1"});
}

TEST(ShadowVolumeCulling, RefusesBadParameters) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("shadow-volume");
  RenderContext context({1, 64});
  for (const char* bad : {"cull=2", "clamp=0.5", "clamp=-1"}) {
    EXPECT_THROW(technique->render(context, test::smallRequest(scene, 16, 16), technique->parse({bad})), InputError)
        << bad;
  }
}

}  // namespace
}  // namespace sl
