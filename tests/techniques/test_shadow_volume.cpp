// shadow-volume: the volume geometry counted by hand on tiny meshes (a
// closed cube, an open quad, a non-manifold fan), then the technique against
// the Embree truth, count for count: z-pass and z-fail, the eye inside a
// volume, and open and non-manifold meshes where silhouette volumes fail.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "open_meshes_scene.h"
#include "square_occluder_scene.h"
#include "technique_test_util.h"
#include "techniques/shadow_volumes/shadow_volume.h"
#include "techniques/shadow_volumes/volume_geometry.h"

namespace sl {
namespace {

using volumes::Facing;
using volumes::VolumeMode;
using test::fan;
using test::openAndNonManifoldScene;

// ---- Tiny meshes ------------------------------------------------------------------

// The unit cube [0, 1]^3 as 12 counter-clockwise triangles over 24 vertices
// (4 per face, as flat-shaded meshes store it): welding must find the 8 corners.
MeshInstance unitCube() {
  MeshInstance cube;
  test::square_occluder_detail::addBox(cube, glm::vec3(0.0f), glm::vec3(1.0f));
  return cube;
}

// Two triangles over the square [0, 1]^2 at height y, facing +y.
MeshInstance openQuad(float y) {
  MeshInstance quad;
  test::square_occluder_detail::addQuad(quad, {{{0, y, 0}, {1, y, 0}, {1, y, 1}, {0, y, 1}}}, {0, 1, 0});
  return quad;
}

volumes::WeldedMesh welded(const MeshInstance& mesh) { return volumes::weldMesh(mesh.positions, mesh.indices); }

volumes::ExtrusionLight sunTowards(const glm::dvec3& towardsLight) {
  volumes::ExtrusionLight light;
  light.directional = true;
  light.direction = -glm::normalize(towardsLight);
  return light;
}

int64_t quadsDrawn(const std::vector<volumes::SideQuad>& quads) {
  int64_t total = 0;
  for (const volumes::SideQuad& q : quads) total += q.multiplicity;
  return total;
}

std::vector<volumes::SideQuad> quadsOf(const MeshInstance& mesh, const volumes::ExtrusionLight& light, VolumeMode mode) {
  const volumes::WeldedMesh w = welded(mesh);
  return volumes::sideQuads(w, volumes::triangleFacings(w, light), mode);
}

// ---- Geometry, by hand ------------------------------------------------------------

TEST(ShadowVolumeGeometry, WeldingFindsTheCubesEightCorners) {
  const volumes::WeldedMesh cube = welded(unitCube());
  EXPECT_EQ(cube.positions.size(), 8u);
  EXPECT_EQ(cube.triangles.size(), 12u);
}

// Light towards (1, 2, 3): faces +x, +y, +z (6 triangles) face it. The
// silhouette is the hexagon of edges between a lit and an unlit face.
TEST(ShadowVolumeGeometry, ClosedCubeQuadCounts) {
  const volumes::ExtrusionLight light = sunTowards({1, 2, 3});
  const MeshInstance cube = unitCube();
  // Per triangle: 6 lit triangles x 3 edges.
  EXPECT_EQ(quadsDrawn(quadsOf(cube, light, VolumeMode::Triangles)), 18);
  // Silhouette: the 6 hexagon edges, once each.
  const auto silhouette = quadsOf(cube, light, VolumeMode::Silhouette);
  EXPECT_EQ(silhouette.size(), 6u);
  EXPECT_EQ(quadsDrawn(silhouette), 6);
  // General: the same 6 edges, each with counter 2 (Bergeron); interior
  // edges (lit-lit, unlit-unlit and the face diagonals) cancel to 0.
  const auto general = quadsOf(cube, light, VolumeMode::General);
  ASSERT_EQ(general.size(), 6u);
  for (const volumes::SideQuad& q : general) EXPECT_EQ(q.multiplicity, 2);
  // Each general quad runs its edge the way the silhouette's lit triangle does.
  for (const volumes::SideQuad& q : general) {
    EXPECT_NE(std::find(silhouette.begin(), silhouette.end(), volumes::SideQuad{q.from, q.to, 1}), silhouette.end());
  }
}

TEST(ShadowVolumeGeometry, OpenQuadQuadCounts) {
  const volumes::ExtrusionLight fromAbove = sunTowards({0.2, 1, 0.1}), fromBelow = sunTowards({0.2, -1, 0.1});
  const MeshInstance quad = openQuad(0.0f);
  // Facing the light: 2 x 3 per triangle; silhouette and general keep the
  // 4 open edges (counter 1), the diagonal (two lit triangles) cancels.
  EXPECT_EQ(quadsDrawn(quadsOf(quad, fromAbove, VolumeMode::Triangles)), 6);
  EXPECT_EQ(quadsDrawn(quadsOf(quad, fromAbove, VolumeMode::Silhouette)), 4);
  const auto lit = quadsOf(quad, fromAbove, VolumeMode::General);
  EXPECT_EQ(lit.size(), 4u);
  EXPECT_EQ(quadsDrawn(lit), 4);
  // Facing away: only the general method makes a volume (the quad, reversed).
  EXPECT_EQ(quadsDrawn(quadsOf(quad, fromBelow, VolumeMode::Triangles)), 0);
  EXPECT_EQ(quadsDrawn(quadsOf(quad, fromBelow, VolumeMode::Silhouette)), 0);
  const auto away = quadsOf(quad, fromBelow, VolumeMode::General);
  EXPECT_EQ(quadsDrawn(away), 4);
  // Reversed: each edge runs opposite to the lit case.
  for (const volumes::SideQuad& q : away) {
    EXPECT_NE(std::find(lit.begin(), lit.end(), volumes::SideQuad{q.to, q.from, 1}), lit.end());
  }
}

// A fin at angle a about z has the normal (-sin a, cos a, 0): it faces a
// light towards +y when cos a > 0.
TEST(ShadowVolumeGeometry, NonManifoldFanCounters) {
  const volumes::ExtrusionLight light = sunTowards({0, 1, 0});
  // All three fins face the light and run the shared edge alike: counter 3.
  {
    const auto quads = quadsOf(fan({-60, 0, 60}), light, VolumeMode::General);
    ASSERT_EQ(quads.size(), 7u);  // the shared edge and 6 open edges
    EXPECT_EQ(quads.front().multiplicity, 3);  // the shared edge is met first
    EXPECT_EQ((std::array<uint32_t, 2>{quads.front().from, quads.front().to}), (std::array<uint32_t, 2>{0, 1}));
    EXPECT_EQ(quadsDrawn(quads), 9);
    // Silhouette: the shared edge has three lit triangles: no quad, the
    // volumes stay open there.
    EXPECT_EQ(quadsDrawn(quadsOf(fan({-60, 0, 60}), light, VolumeMode::Silhouette)), 6);
  }
  // One fin lit (0 degrees), two away (120, 240): +1 - 1 - 1 = -1, drawn
  // once from (0,0,1) to (0,0,0).
  {
    const MeshInstance mixed = fan({0, 120, 240});
    const volumes::WeldedMesh w = welded(mixed);
    const std::vector<Facing> facings = volumes::triangleFacings(w, light);
    EXPECT_EQ(facings, (std::vector<Facing>{Facing::Light, Facing::Away, Facing::Away}));
    const auto quads = volumes::sideQuads(w, facings, VolumeMode::General);
    ASSERT_EQ(quads.size(), 7u);
    EXPECT_EQ(quads.front(), (volumes::SideQuad{1, 0, 1}));
    EXPECT_EQ(quadsDrawn(quads), 7);
    // Silhouette: the lit fin's three edges (one lit triangle each); the
    // unlit fins cast nothing.
    const auto silhouette = quadsOf(mixed, light, VolumeMode::Silhouette);
    EXPECT_EQ(quadsDrawn(silhouette), 3);
    EXPECT_EQ(silhouette.front(), (volumes::SideQuad{0, 1, 1}));
    EXPECT_EQ(quadsDrawn(quadsOf(mixed, light, VolumeMode::Triangles)), 3);
  }
}

// The drawable geometry: vertex counts, and caps only when asked.
TEST(ShadowVolumeGeometry, DrawableGeometryOfTheCube) {
  const volumes::WeldedMesh cube = welded(unitCube());
  volumes::ExtrusionLight lamp;
  lamp.position = {3.0, 4.0, 5.0};
  volumes::VolumeGeometry zpass, zfail;
  volumes::appendVolume(cube, 0, lamp, VolumeMode::Silhouette, volumes::Caps::None, zpass);
  volumes::appendVolume(cube, 0, lamp, VolumeMode::Silhouette, volumes::Caps::LightAndDark, zfail);
  // 8 corners and their 8 extrusions (w = 0, pointing away from the lamp).
  ASSERT_EQ(zpass.vertices.size(), 16u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(zpass.vertices[i].w, 1.0f);
    EXPECT_EQ(zpass.vertices[8 + i].w, 0.0f);
    const glm::vec3 away = glm::vec3(zpass.vertices[i]) - glm::vec3(lamp.position);
    EXPECT_EQ(glm::vec3(zpass.vertices[8 + i]), away);
  }
  EXPECT_EQ(zpass.sideQuadCount, 6);       // the lamp sees three faces: a hexagon
  EXPECT_EQ(zpass.sides.size(), 6u * 6u);  // two triangles per quad
  EXPECT_TRUE(zpass.caps.empty());
  EXPECT_EQ(zfail.caps.size(), 6u * 2u * 3u);  // 6 lit triangles, light and dark cap each
  // A directional light: one vertex at infinity, one triangle per quad, no dark cap.
  volumes::VolumeGeometry sun;
  volumes::appendVolume(cube, 0, sunTowards({1, 2, 3}), VolumeMode::General, volumes::Caps::LightAndDark, sun);
  EXPECT_EQ(sun.vertices.size(), 9u);
  EXPECT_EQ(sun.sides.size(), 12u * 3u);
  EXPECT_EQ(sun.caps.size(), 12u * 3u);
}

// Side quads face out of their volume: the lit triangle's quads seen from
// outside the prism are counter-clockwise.
TEST(ShadowVolumeGeometry, SideQuadsFaceOutOfTheVolume) {
  const volumes::WeldedMesh quad = welded(openQuad(1.0f));
  volumes::ExtrusionLight lamp;
  lamp.position = {0.5, 3.0, 0.5};
  volumes::VolumeGeometry geometry;
  volumes::appendVolume(quad, 0, lamp, VolumeMode::General, volumes::Caps::None, geometry);
  ASSERT_EQ(geometry.sides.size(), 4u * 6u);
  const glm::dvec3 inside(0.5, 0.5, 0.5);  // below the quad, in its shadow
  for (size_t t = 0; t < geometry.sides.size(); t += 3) {
    // Triangles (a, a', b') and (a, b', b): a' and b' are directions.
    const glm::dvec4 a(geometry.vertices[geometry.sides[t]]), b(geometry.vertices[geometry.sides[t + 1]]),
        c(geometry.vertices[geometry.sides[t + 2]]);
    const glm::dvec3 pa(a), pb = b.w == 0.0 ? pa + glm::dvec3(b) : glm::dvec3(b),
                     pc = c.w == 0.0 ? pa + glm::dvec3(c) : glm::dvec3(c);
    const glm::dvec3 normal = glm::cross(pb - pa, pc - pa);
    if (glm::length(normal) == 0.0) continue;
    EXPECT_LT(glm::dot(normal, inside - pa), 0.0) << "triangle " << t / 3;
  }
}

TEST(ShadowVolumeGeometry, VolumesContainingAPoint) {
  const volumes::WeldedMesh cube = welded(unitCube());
  const volumes::ExtrusionLight light = sunTowards({0.1, 1, 0.2});
  const glm::dvec3 below(0.5, -2.0, 0.5), beside(3.0, 0.5, 0.5);
  // Below the cube: one closed volume, or two triangles (top and bottom).
  EXPECT_EQ(volumes::volumesContaining(cube, light, VolumeMode::Silhouette, below), 1);
  EXPECT_EQ(volumes::volumesContaining(cube, light, VolumeMode::Triangles, below), 1);
  EXPECT_EQ(volumes::volumesContaining(cube, light, VolumeMode::General, below), 2);
  EXPECT_EQ(volumes::volumesContaining(cube, light, VolumeMode::General, beside), 0);
}

TEST(ShadowVolumeGeometry, RefusesAnUnknownMode) {
  EXPECT_THROW(volumes::volumeModeFromName("silhouettes"), InputError);
}


// ---- The technique against the truth ----------------------------------------------

struct Judged {
  report::ClassCounts counts;
  int64_t stencilErrors = 0;
  int64_t stencilErrorsAtEdges = 0;  // where the true count changes within 2 pixels
  std::map<int, int64_t> histogram;  // stencil - expected -> pixels
  Frame frame;
};

// Renders shadow-volume at 160 x 100 and judges light `light`, with its
// stencil checked against `expected` (the truth counts its crossings).
Judged judge(const Scene& scene, const std::vector<std::string>& sets, int light, report::ExpectedStencil expected,
             const Camera* camera = nullptr) {
  const Technique* technique = findTechnique("shadow-volume");
  FrameRequest request = test::smallRequest(scene, 160, 100);
  if (camera) request.camera = *camera;
  request.stencilLight = light;
  RenderContext context({2, 32});
  Judged judged;
  judged.frame = technique->render(context, request, technique->parse(sets));
  const truth::GroundTruth groundTruth(scene);
  truth::TruthOptions truthOptions;
  truthOptions.crossingsLight = light;
  const truth::TruthFrame truth = groundTruth.compute(judged.frame, request.camera, request.lights, truthOptions);
  report::ClassifyOptions options;
  options.light = light;
  options.contactDistance = report::contactDistanceFor(scene);
  options.expectedStencil = std::move(expected);
  const report::Classification c = report::classify(judged.frame, truth, request.lights, options);
  judged.counts = c.counts;
  judged.stencilErrors = c.stencilCountErrors;
  judged.stencilErrorsAtEdges = c.stencilCountErrorsAtEdges;
  judged.histogram = c.stencilErrorHistogram;
  return judged;
}

std::vector<std::string> settings(const char* counting, const char* volume, const char* eyeCorrection = "1") {
  return {std::string("counting=") + counting, std::string("volume=") + volume,
          std::string("eye_correction=") + eyeCorrection};
}

ShadowVolumeFill fillOf(const Scene& scene, const std::vector<std::string>& sets, Frame& frame,
                        const Camera* camera = nullptr) {
  const Technique* technique = findTechnique("shadow-volume");
  FrameRequest request = test::smallRequest(scene, 160, 100);
  if (camera) request.camera = *camera;
  RenderContext context({2, 32});
  return renderShadowVolumes(context, request, technique->parse(sets), frame);
}

// Every tolerance of these tests: a pixel whose shadow ray grazes a volume
// edge (a shadow boundary) may be decided one way by the rasterizer's fill
// rule on the volume's faces and the other way by Embree's watertight ray
// test. Such pixels lie on a true shadow boundary (the aliasing tag of
// classify), and they are few: at most 0.1 % of the judged pixels. Away
// from a boundary no pixel may be false, and away from a count edge (a
// change of the true count within 2 pixels) no count may be wrong.
constexpr double kEdgePixelShare = 0.001;

void expectMatchesTheTruth(const Judged& j, const std::string& what) {
  EXPECT_GT(j.counts.counted, 1000) << what;
  EXPECT_EQ(j.counts.bias(), 0) << what << ": false pixels away from every shadow boundary";
  EXPECT_LE(double(j.counts.aliasing()), kEdgePixelShare * double(j.counts.counted)) << what;
  EXPECT_LE(double(j.stencilErrors), kEdgePixelShare * double(j.counts.counted)) << what;
  EXPECT_EQ(j.stencilErrors - j.stencilErrorsAtEdges, 0) << what << ": count errors away from every count edge";
}

report::ExpectedStencil expectedFor(const char* volume) {
  // Triangle and silhouette volumes hold the light-facing crossings; the
  // general method's every crossing (two per closed occluder).
  return std::string(volume) == "general" ? report::ExpectedStencil(report::expectedTriangleVolumes)
                                          : report::ExpectedStencil(report::expectedClosedVolumes);
}

TEST(ShadowVolume, SquareOccluderMatchesTheTruthCountForCount) {
  const test::SquareOccluderScene square;
  for (const char* counting : {"zpass", "zfail"}) {
    for (const char* volume : {"triangles", "silhouette", "general"}) {
      expectMatchesTheTruth(judge(square.scene, settings(counting, volume), 0, expectedFor(volume)),
                            std::string(counting) + " " + volume);
    }
  }
}

// The default scene: its open box casts through its unlit walls, which only
// the general method turns into volumes. Each light's stencil is checked
// against that light's crossings, the lamp's and the sun's.
TEST(ShadowVolume, DefaultSceneGeneralMethodMatchesTheTruth) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  for (const char* counting : {"zpass", "zfail"}) {
    for (int light = 0; light < 2; ++light) {
      expectMatchesTheTruth(judge(scene, settings(counting, "general"), light, expectedFor("general")),
                            std::string(counting) + " light " + std::to_string(light));
    }
  }
}

TEST(ShadowVolume, DefaultSceneSilhouetteCountsMatchTheLightFacingCrossings) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  for (const char* counting : {"zpass", "zfail"}) {
    const Judged j = judge(scene, settings(counting, "silhouette"), 0, expectedFor("silhouette"));
    EXPECT_LE(double(j.stencilErrors), kEdgePixelShare * double(j.counts.counted)) << counting;
  }
}

// The eye under the square occluder, inside its volume: z-pass counts one
// too few everywhere unless the clear starts at the eye's count; z-fail
// counts to infinity and needs no correction.
TEST(ShadowVolume, EyeInsideAVolume) {
  const test::SquareOccluderScene square;
  Camera camera = square.scene.cameras.front();
  camera.eye = {0.0f, 0.5f, 0.0f};
  camera.target = {3.0f, 0.0f, 1.5f};
  // The eye's ray to the light enters the box: it is in one volume.
  const volumes::WeldedMesh box = welded(square.scene.meshes[size_t(test::SquareOccluderScene::kOccluder)]);
  const volumes::ExtrusionLight sun = volumes::extrusionLightOf(square.scene.lights[0]);
  ASSERT_EQ(volumes::volumesContaining(box, sun, VolumeMode::Silhouette, glm::dvec3(camera.eye)), 1);

  for (const char* volume : {"silhouette", "general"}) {
    const Judged wrong = judge(square.scene, settings("zpass", volume, "0"), 0, expectedFor(volume), &camera);
    // Every judged pixel is off by the eye's count (one volume, or two
    // triangles for the general method): all of them are false.
    EXPECT_EQ(wrong.stencilErrors, wrong.counts.counted) << volume;
    EXPECT_GT(double(wrong.counts.falseTotal()), 0.99 * double(wrong.counts.counted)) << volume;
    expectMatchesTheTruth(judge(square.scene, settings("zpass", volume, "1"), 0, expectedFor(volume), &camera),
                          std::string("zpass corrected ") + volume);
    expectMatchesTheTruth(judge(square.scene, settings("zfail", volume, "0"), 0, expectedFor(volume), &camera),
                          std::string("zfail ") + volume);
  }
}

// The eye just outside the occluder's volume, the near plane (0.5 ahead)
// partly inside it: a z-pass count that started at the near plane would be
// off by one where the near plane is in the volume; counting from next to
// the eye keeps the eye correction (0 here) exact. z-fail does not care.
TEST(ShadowVolume, NearPlaneInAVolumeThatTheEyeIsNotIn) {
  const test::SquareOccluderScene square;
  Camera camera = square.scene.cameras.front();
  camera.eye = {1.5f, 0.5f, 0.0f};  // its ray to the light passes 0.1 beside the box
  camera.target = {-3.0f, 0.0f, 0.5f};
  camera.nearPlane = 0.5f;
  const volumes::WeldedMesh box = welded(square.scene.meshes[size_t(test::SquareOccluderScene::kOccluder)]);
  const volumes::ExtrusionLight sun = volumes::extrusionLightOf(square.scene.lights[0]);
  ASSERT_EQ(volumes::volumesContaining(box, sun, VolumeMode::General, glm::dvec3(camera.eye)), 0);
  Frame frame;
  EXPECT_EQ(fillOf(square.scene, settings("mixed", "general"), frame, &camera).zfailMeshes, 1);  // it reaches the near plane
  for (const char* counting : {"zpass", "zfail"}) {
    expectMatchesTheTruth(judge(square.scene, settings(counting, "general"), 0, expectedFor("general"), &camera),
                          counting);
  }
}

// ---- Open and non-manifold meshes ------------------------------------------------

TEST(ShadowVolume, GeneralMethodIsRightOnOpenAndNonManifoldMeshes) {
  const Scene scene = openAndNonManifoldScene();
  for (const char* counting : {"zpass", "zfail"}) {
    expectMatchesTheTruth(judge(scene, settings(counting, "general"), 0, expectedFor("general")), counting);
  }
}

TEST(ShadowVolume, SilhouetteVolumesFailOnOpenAndNonManifoldMeshes) {
  const Scene scene = openAndNonManifoldScene();
  for (const char* counting : {"zpass", "zfail"}) {
    const Judged j = judge(scene, settings(counting, "silhouette"), 0, expectedFor("silhouette"));
    // The unlit quad's shadow is missing: false light, well inside it too.
    EXPECT_GT(j.counts.falseLight(), 200) << counting;
    EXPECT_GT(j.counts.bias(), 100) << counting;
    // The fan's shared edge (three lit fins) has no quad: the volumes are
    // open there and the counts go wrong over a whole region.
    EXPECT_GT(j.stencilErrors, 200) << counting;
  }
}

// ---- Mixed counting and fill ------------------------------------------------------

// The hull of a rectangle at z = 0 ([-1, 1]^2) and a light.
TEST(ShadowVolumeGeometry, WhichVolumesMayReachTheNearRectangle) {
  const std::array<glm::dvec3, 4> rectangle{{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}};
  auto box = [](const glm::dvec3& centre) { return std::pair{centre - glm::dvec3(0.1), centre + glm::dvec3(0.1)}; };
  volumes::ExtrusionLight lamp;
  lamp.position = {0, 0, 10};
  const std::pair<glm::dvec3, glm::dvec3> between = box({0, 0, 5}), beside = box({5, 0, 5}), behind = box({0, 0, -5}),
                                          beyond = box({0, 0, 12}), nearCorner = box({0.55, 0.55, 5});
  EXPECT_TRUE(volumes::volumeMayReachRectangle(between.first, between.second, lamp, rectangle));
  EXPECT_TRUE(volumes::volumeMayReachRectangle(nearCorner.first, nearCorner.second, lamp, rectangle));
  EXPECT_FALSE(volumes::volumeMayReachRectangle(beside.first, beside.second, lamp, rectangle));
  EXPECT_FALSE(volumes::volumeMayReachRectangle(behind.first, behind.second, lamp, rectangle));
  EXPECT_FALSE(volumes::volumeMayReachRectangle(beyond.first, beyond.second, lamp, rectangle));
  // A sun towards +z: the rectangle swept up to infinity.
  const volumes::ExtrusionLight sun = sunTowards({0, 0, 1});
  const auto high = box({0, 0, 100}), highBeside = box({3, 0, 100});
  EXPECT_TRUE(volumes::volumeMayReachRectangle(high.first, high.second, sun, rectangle));
  EXPECT_FALSE(volumes::volumeMayReachRectangle(highBeside.first, highBeside.second, sun, rectangle));
  EXPECT_FALSE(volumes::volumeMayReachRectangle(behind.first, behind.second, sun, rectangle));
}


// Mixed counting: the same counts as z-fail, with the dark caps of the
// volumes that cannot reach the near plane left out.
TEST(ShadowVolume, MixedCountsAsZFailWithLessCapFill) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  Frame zfail, mixed;
  const ShadowVolumeFill zfailFill = fillOf(scene, settings("zfail", "general"), zfail);
  const ShadowVolumeFill mixedFill = fillOf(scene, settings("mixed", "general"), mixed);
  // The same count on every covered pixel (background pixels hold what the
  // faces in front of the cleared depth left, which differs by method).
  int64_t differ = 0;
  for (size_t p = 0; p < zfail.stencil.size(); ++p)
    if (zfail.position[p].w > 0.0f) differ += zfail.stencil[p] != mixed.stencil[p];
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(zfail.visibility, mixed.visibility);
  // The default camera is outside every volume: all meshes go z-pass.
  EXPECT_EQ(mixedFill.zfailMeshes, 0);
  EXPECT_EQ(mixedFill.zpassMeshes, int(2 * scene.meshes.size()));
  EXPECT_EQ(mixedFill.sideFragments, zfailFill.sideFragments);
  EXPECT_LT(mixedFill.capFragments, zfailFill.capFragments);
  EXPECT_GT(zfailFill.stencilWrites, 0);
}

TEST(ShadowVolume, MixedSendsTheVolumeAroundTheEyeToZFail) {
  const test::SquareOccluderScene square;
  Camera camera = square.scene.cameras.front();
  camera.eye = {0.0f, 0.5f, 0.0f};
  camera.target = {3.0f, 0.0f, 1.5f};
  Frame frame;
  const ShadowVolumeFill fill = fillOf(square.scene, settings("mixed", "general", "0"), frame, &camera);
  // The occluder's volume holds the eye; the ground's and the ramp's lie beyond it.
  EXPECT_EQ(fill.zfailMeshes, 1);
  EXPECT_EQ(fill.zpassMeshes, 2);
  expectMatchesTheTruth(judge(square.scene, settings("mixed", "general", "0"), 0, expectedFor("general"), &camera),
                        "mixed, eye inside");
}

// The add-k extension draws each general-method quad once: the same count
// on every pixel as drawing it k times, in fewer side fragments.
TEST(ShadowVolume, AddKGivesTheCountsOfRepeatedQuads) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Scene open = openAndNonManifoldScene();  // its fan's shared edge has k = 3
  for (const Scene* s : {static_cast<const Scene*>(&scene), &open}) {
    for (const char* counting : {"zpass", "zfail"}) {
      std::vector<std::string> repeat = settings(counting, "general"), addK = repeat;
      addK.push_back("multiplicity=add_k");
      Frame a, b;
      const ShadowVolumeFill repeated = fillOf(*s, repeat, a), added = fillOf(*s, addK, b);
      EXPECT_EQ(a.stencil, b.stencil) << counting;
      EXPECT_EQ(a.visibility, b.visibility) << counting;
      EXPECT_EQ(repeated.sideQuads, added.sideQuads);
      EXPECT_LT(added.sideFragments, repeated.sideFragments) << counting;
    }
  }
}

// ---- Fill per pixel ----------------------------------------------------------------

// Frame::stencilFill counts every fragment the side and cap draws cover:
// its sum is the fill totals, and recording it changes no stencil value.
TEST(ShadowVolume, FillPerPixelSumsToTheFillTotals) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("shadow-volume");
  for (const char* counting : {"zpass", "zfail", "mixed"}) {
    FrameRequest request = test::smallRequest(scene, 160, 100);
    RenderContext context({2, 32});
    Frame plain, recorded;
    const ShadowVolumeFill plainFill = renderShadowVolumes(context, request, technique->parse(settings(counting, "general")), plain);
    EXPECT_TRUE(plain.stencilFill.empty()) << counting;
    request.recordStencilFill = true;
    const ShadowVolumeFill fill = renderShadowVolumes(context, request, technique->parse(settings(counting, "general")), recorded);
    ASSERT_EQ(recorded.stencilFill.size(), size_t(160 * 100)) << counting;
    int64_t sum = 0;
    for (const uint32_t n : recorded.stencilFill) sum += int64_t(n);
    EXPECT_EQ(sum, fill.sideFragments + fill.capFragments) << counting;
    EXPECT_EQ(fill.sideFragments, plainFill.sideFragments) << counting;
    EXPECT_EQ(fill.capFragments, plainFill.capFragments) << counting;
    EXPECT_EQ(recorded.stencil, plain.stencil) << counting;
    EXPECT_EQ(recorded.visibility, plain.visibility) << counting;
    // Some pixel is covered by several faces of both lights' volumes.
    EXPECT_GE(*std::max_element(recorded.stencilFill.begin(), recorded.stencilFill.end()), 4u) << counting;
    RenderContext one({1, 64});
    Frame single;
    renderShadowVolumes(one, request, technique->parse(settings(counting, "general")), single);
    EXPECT_EQ(single.stencilFill, recorded.stencilFill) << counting << ": the same for every thread count";
  }
}

// ---- The camera inside two volumes ---------------------------------------------------

// The built-in nested-volumes scene stands the eye under two canopies:
// z-pass without the correction starts two short (the general method's
// count: two triangles, the canopy's top and bottom, per volume), z-fail and
// corrected z-pass are right; the pillar's volume nests in the slab's.
TEST(ShadowVolume, NestedVolumesSceneHoldsTheEyeInTwoVolumes) {
  Scene scene = makeNestedVolumesScene();
  addDefaultViewAndLights(scene);
  const volumes::ExtrusionLight sun = volumes::extrusionLightOf(scene.lights[0]);
  const glm::dvec3 eye(scene.cameras[0].eye);
  int containing = 0;
  for (const MeshInstance& mesh : scene.meshes)
    containing += volumes::volumesContaining(welded(mesh), sun, VolumeMode::Silhouette, eye);
  EXPECT_EQ(containing, 2);
  for (const char* volume : {"silhouette", "general"}) {
    expectMatchesTheTruth(judge(scene, settings("zfail", volume), 0, expectedFor(volume)),
                          std::string("zfail ") + volume);
    expectMatchesTheTruth(judge(scene, settings("zpass", volume, "1"), 0, expectedFor(volume)),
                          std::string("zpass corrected ") + volume);
    // Uncorrected, every count is short by the eye's: two volumes, or four
    // triangles for the general method.
    const Judged wrong = judge(scene, settings("zpass", volume, "0"), 0, expectedFor(volume));
    const int eyeCount = std::string(volume) == "general" ? 4 : 2;
    EXPECT_EQ(wrong.stencilErrors, wrong.counts.counted) << volume;
    EXPECT_GE(double(wrong.histogram.at(-eyeCount)), (1.0 - kEdgePixelShare) * double(wrong.counts.counted)) << volume;
  }
}

// ---- Determinism and parameters ---------------------------------------------------

TEST(ShadowVolume, IdenticalForEveryThreadCount) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("shadow-volume");
  const FrameRequest request = test::smallRequest(scene, 120, 80);
  for (const char* counting : {"zpass", "zfail", "mixed"}) {
    for (const char* volume : {"triangles", "silhouette", "general"}) {
      test::expectSameForAnyThreadCount(scene, "shadow-volume", settings(counting, volume));
      if (std::string(volume) == "general") {
        std::vector<std::string> addK = settings(counting, volume);
        addK.push_back("multiplicity=add_k");
        test::expectSameForAnyThreadCount(scene, "shadow-volume", addK);
      }
      RenderContext one({1, 64}), two({2, 16});
      const Frame a = technique->render(one, request, technique->parse(settings(counting, volume)));
      const Frame b = technique->render(two, request, technique->parse(settings(counting, volume)));
      EXPECT_EQ(a.stencil, b.stencil) << counting << " " << volume;
      EXPECT_EQ(a.visibility, b.visibility) << counting << " " << volume;
    }
  }
}

TEST(ShadowVolume, RefusesBadParameters) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("shadow-volume");
  RenderContext context({1, 64});
  for (const char* bad : {"counting=zmiddle", "volume=edges", "eye_correction=2", "eye_correction=yes", "multiplicity=twice"}) {
    EXPECT_THROW(technique->render(context, test::smallRequest(scene, 16, 16), technique->parse({bad})), InputError)
        << bad;
  }
}

}  // namespace
}  // namespace sl
