// planar-reflection: the reflection's mathematics, the stencil mask and the
// user clip plane, the two methods against each other, and the technique
// against the truth's mirror rays on the built-in mirror scene.
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/reflection_error.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/reflections/mirrors.h"
#include "techniques/reflections/planar_reflection.h"
#include "technique_test_util.h"

namespace sl {
namespace {

const glm::vec4 kPlanes[] = {
    {0.0f, 0.0f, 1.0f, 0.0f},  // z = 0: the lecture's S(1, 1, -1)
    {0.0f, 1.0f, 0.0f, -0.25f},
    glm::vec4(glm::normalize(glm::vec3(0.3f, -0.8f, 0.5f)), 2.0f),
    glm::vec4(glm::normalize(glm::vec3(-1.0f, 0.1f, 0.02f)), -7.5f),
};

TEST(ReflectionMatrix, IsAnInvolutionThatFlipsOrientation) {
  for (const glm::vec4& plane : kPlanes) {
    const glm::mat4 r = reflectionMatrix(plane);
    const glm::mat4 rr = r * r;
    for (int c = 0; c < 4; ++c)
      for (int row = 0; row < 4; ++row) EXPECT_NEAR(rr[c][row], c == row ? 1.0f : 0.0f, 1e-5f);
    EXPECT_NEAR(glm::determinant(r), -1.0f, 1e-5f);
    // A counter-clockwise triangle turns clockwise: its normal reverses
    // relative to the reflected normal.
    const glm::vec3 a(0.1f, 0.2f, 0.3f), b(1.0f, 0.0f, 0.5f), c(0.0f, 1.0f, -0.2f);
    const glm::vec3 n = glm::cross(b - a, c - a);
    const glm::vec3 ra(r * glm::vec4(a, 1)), rb(r * glm::vec4(b, 1)), rc(r * glm::vec4(c, 1));
    EXPECT_LT(glm::dot(glm::cross(rb - ra, rc - ra), reflectDirection(plane, n)), 0.0f);
  }
}

TEST(ReflectionMatrix, ZPlaneIsTheLectureScaling) {
  const glm::mat4 r = reflectionMatrix({0, 0, 1, 0});
  EXPECT_EQ(r, glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, -1, 0), glm::vec4(0, 0, 0, 1)));
}

TEST(ReflectionMatrix, MirrorsPointsThroughThePlane) {
  for (const glm::vec4& plane : kPlanes) {
    const glm::mat4 r = reflectionMatrix(plane);
    const glm::vec3 p(1.5f, -0.5f, 2.0f);
    const glm::vec3 q(r * glm::vec4(p, 1.0f));
    EXPECT_NEAR(glm::dot(plane, glm::vec4(q, 1)), -glm::dot(plane, glm::vec4(p, 1)), 1e-4f);
    EXPECT_NEAR(glm::distance(q, reflectPoint(plane, p)), 0.0f, 1e-4f);
    const glm::vec3 onPlane = p - glm::dot(plane, glm::vec4(p, 1)) * glm::vec3(plane);
    EXPECT_NEAR(glm::distance(glm::vec3(r * glm::vec4(onPlane, 1)), onPlane), 0.0f, 1e-4f);  // fixed
  }
}

TEST(ReflectedCamera, SeesTheMirrorImageOfTheCamera) {
  Camera camera;
  camera.eye = {1, 2, 5};
  camera.target = {0, 1, 0};
  const glm::vec4 plane(0, 0, 1, 2);  // z = -2
  const Camera r = reflectCamera(camera, plane);
  EXPECT_EQ(r.eye, glm::vec3(1, 2, -9));
  EXPECT_EQ(r.target, glm::vec3(0, 1, -4));
  // The right-handed reflected camera's view is the true reflection's (the
  // view matrix times R) up to the sign of x.
  const glm::mat4 reflectedView = camera.viewFromWorld() * reflectionMatrix(plane);
  const glm::mat4 flippedX = glm::mat4(glm::vec4(-1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, 1, 0),
                                       glm::vec4(0, 0, 0, 1)) * r.viewFromWorld();
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) EXPECT_NEAR(reflectedView[c][row], flippedX[c][row], 1e-4f);
}

TEST(Mirrors, FoundByMaterialOrByName) {
  const Scene scene = makeMirrorScene();
  const std::vector<Mirror> mirrors = findMirrors(scene, "", true, "test");
  ASSERT_EQ(mirrors.size(), 2u);
  EXPECT_EQ(scene.meshes[size_t(mirrors[0].meshId)].name, "mirror_floor");
  EXPECT_NEAR(glm::distance(mirrors[0].plane, glm::vec4(0, 1, 0, -0.01f)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(mirrors[1].plane, glm::vec4(0, 0, 1, 6.0f)), 0.0f, 1e-5f);
  EXPECT_EQ(findMirrors(scene, "mirror_wall", true, "test").size(), 1u);
  EXPECT_TRUE(findMirrors(makeDefaultScene(), "", true, "test").empty());
}

TEST(Mirrors, BadMirrorsAreRefusedByName) {
  const Scene scene = makeMirrorScene();
  EXPECT_THROW(findMirrors(scene, "sphere", true, "planar-reflection"), InputError);  // not planar
  EXPECT_EQ(findMirrors(scene, "sphere", false, "environment-map").size(), 1u);
  EXPECT_THROW(findMirrors(scene, "no_such_node", true, "planar-reflection"), InputError);
  try {
    findMirrors(scene, "sphere", true, "planar-reflection");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'sphere' is not planar"), std::string::npos) << e.what();
  }
}

TEST(PlanarReflection, BadParametersAreRefused) {
  const Scene scene = makeMirrorScene();
  const Technique* technique = findTechnique("planar-reflection");
  RenderContext context({1, 64});
  const FrameRequest request = test::smallRequest(scene, 32, 24);
  for (const std::vector<std::string>& sets :
       std::vector<std::vector<std::string>>{{"method=mirrored"}, {"depth=0"}, {"depth=1.5"}, {"depth=5"},
                                             {"shadows=planar-reflection"}, {"shadows=no-such"},
                                             {"method=geometry", "shadows=pcf"}, {"mirror_opacity=2"},
                                             {"mirror=sphere"}}) {
    EXPECT_THROW(technique->render(context, request, technique->parse(sets)), InputError) << sets.front();
  }
}

// The request's scene with planar-reflection and these settings.
Frame renderReflection(const FrameRequest& request, const std::vector<std::string>& sets) {
  RenderContext context({2, 32});
  const Technique* technique = findTechnique("planar-reflection");
  return technique->render(context, request, technique->parse(sets));
}

std::set<int32_t> mirrorIds(const Scene& scene) {
  std::set<int32_t> ids;
  for (const Mirror& m : findMirrors(scene, "", true, "test")) ids.insert(m.meshId);
  return ids;
}

TEST(PlanarReflection, StencilConfinesTheReflectionToTheMirrorPixels) {
  const Scene scene = makeMirrorScene();
  const FrameRequest request = test::smallRequest(scene, 160, 90);
  const std::set<int32_t> mirrors = mirrorIds(scene);
  RenderContext context({2, 32});
  const Frame plain = findTechnique("raytraced-shadow")->render(context, request, {});
  for (const char* method : {"method=geometry", "method=camera"}) {
    const Frame frame = renderReflection(request, {method, "shadows=raytraced-shadow"});
    int64_t mirrorPixels = 0;
    for (size_t p = 0; p < frame.reflection.size(); ++p) {
      const bool isMirror = mirrors.count(frame.meshId[p]) > 0;
      mirrorPixels += isMirror;
      ASSERT_EQ(frame.reflection[p].w > 0.0f, isMirror) << method << " pixel " << p;
      // Outside the mirrors the frame is the shadow technique's, to the bit.
      if (!isMirror) {
        ASSERT_EQ(0, std::memcmp(&frame.color[p], &plain.color[p], sizeof(glm::vec4))) << method << p;
      }
    }
    EXPECT_GT(mirrorPixels, 1500) << method;
  }
}

TEST(PlanarReflection, GeometryAndCameraMethodsGiveTheSameMirrorPixels) {
  const Scene scene = makeMirrorScene();
  const FrameRequest request = test::smallRequest(scene, 160, 90);
  for (const char* depth : {"depth=1", "depth=2"}) {
    const Frame geometry = renderReflection(request, {"method=geometry", depth, "shadows=raytraced-shadow"});
    const Frame camera = renderReflection(request, {"method=camera", depth, "shadows=raytraced-shadow"});
    int64_t mirrorPixels = 0, different = 0;
    for (size_t p = 0; p < geometry.reflection.size(); ++p) {
      ASSERT_EQ(geometry.reflection[p].w, camera.reflection[p].w);
      if (geometry.reflection[p].w <= 0.0f) continue;
      ++mirrorPixels;
      const glm::vec3 d = glm::abs(glm::vec3(geometry.reflection[p]) - glm::vec3(camera.reflection[p]));
      different += std::max({d.x, d.y, d.z}) > 1e-3f;
    }
    // Up to the fill rule: the camera method's image is mirrored, so its
    // top-left rule is a top-right one; only pixel centres exactly on an
    // edge can differ, a handful on this scene.
    EXPECT_LE(double(different), 0.002 * double(mirrorPixels)) << depth << ": " << different;
  }
}

// A mirror wall at z = 0 facing +z, a box straddling it, and a box wholly
// behind it, in distinct pure colours.
Scene straddlingScene() {
  Scene scene = makeDefaultScene();
  scene.meshes.resize(1);  // the ground only
  Material mirror;
  mirror.metallicFactor = 1.0f;
  mirror.roughnessFactor = 0.0f;
  Material red, magenta;
  red.baseColorFactor = {1, 0, 0, 1};
  magenta.baseColorFactor = {1, 0, 1, 1};
  red.metallicFactor = magenta.metallicFactor = 0.0f;
  const int first = int(scene.materials.size());
  scene.materials.insert(scene.materials.end(), {mirror, red, magenta});
  auto quad = [](std::string name, int material, std::vector<glm::vec3> corners, glm::vec3 normal) {
    MeshInstance mesh;
    mesh.name = std::move(name);
    mesh.materialIndex = material;
    mesh.positions = std::move(corners);
    mesh.normals.assign(4, normal);
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
  };
  scene.meshes.push_back(quad("wall", first, {{-4, 0, 0}, {4, 0, 0}, {4, 4, 0}, {-4, 4, 0}}, {0, 0, 1}));
  auto box = [&](std::string name, int material, glm::vec3 lo, glm::vec3 hi) {
    MeshInstance mesh;
    mesh.name = std::move(name);
    mesh.materialIndex = material;
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}};
    for (const auto& f : faces) {
      const uint32_t base = uint32_t(mesh.positions.size());
      const glm::vec3 n = glm::normalize(glm::cross(c[f[1]] - c[f[0]], c[f[2]] - c[f[0]]));
      for (int k = 0; k < 4; ++k) {
        mesh.positions.push_back(c[f[k]]);
        mesh.normals.push_back(n);
      }
      mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return mesh;
  };
  scene.meshes.push_back(box("straddling", first + 1, {-1.5f, 0.5f, -1.0f}, {-0.5f, 1.5f, 1.0f}));
  scene.meshes.push_back(box("behind", first + 2, {1.0f, 0.5f, -3.0f}, {2.0f, 1.5f, -2.0f}));
  for (MeshInstance& mesh : scene.meshes) mesh.updateBounds();
  scene.cameras.front().eye = {3.0f, 2.5f, 6.0f};
  scene.cameras.front().target = {-0.5f, 1.0f, 0.0f};
  scene.updateBounds();
  return scene;
}

TEST(PlanarReflection, UserClipPlaneRemovesWhatLiesBehindTheMirror) {
  const Scene scene = straddlingScene();
  const FrameRequest request = test::smallRequest(scene, 192, 128);
  const truth::GroundTruth groundTruth(scene);
  for (const char* method : {"method=geometry", "method=camera"}) {
    const Frame frame = renderReflection(request, {method, "shadows=raytraced-shadow"});
    truth::TruthOptions options;
    truth::traceReflectionsOf(frame, options);
    const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, options);
    // Pure red (the straddling box) and magenta (the box behind) are the
    // only surfaces without green.
    int64_t red = 0, redTruth = 0, magenta = 0;
    for (size_t p = 0; p < frame.reflection.size(); ++p) {
      if (frame.reflection[p].w <= 0.0f) continue;
      const glm::vec4 c = frame.reflection[p], t = truth.reflectionColor[p];
      red += c.g == 0.0f && c.b == 0.0f && c.r > 0.0f;
      redTruth += t.g == 0.0f && t.b == 0.0f && t.r > 0.0f;
      magenta += c.g == 0.0f && c.b > 0.0f;
    }
    EXPECT_EQ(magenta, 0) << method;
    // The straddling box's front half is seen in the mirror, as much of it
    // as the truth sees (its half behind the mirror would add its back face).
    EXPECT_GT(redTruth, 200) << method;
    EXPECT_NEAR(double(red), double(redTruth), 0.02 * double(redTruth)) << method;
  }
}

// On the mirror scene, against Embree's mirror rays shaded the same way
// with the same hard shadows (shadows=raytraced-shadow): what is left is
// the rasterizer's fill rule and interpolation (a pixel centre on an edge
// the rasterizer and Embree decide differently; float rounding of the
// reflected positions). At 640 x 360 one pixel in 44,805 is off by more than
// 0.05; at this size we allow 0.2 % and an RMS of 0.005 (a visible error
// on every pixel would be 0.05 and more).
TEST(PlanarReflection, MatchesTheTruthOnTheMirrorScene) {
  const Scene scene = makeMirrorScene();
  const FrameRequest request = test::smallRequest(scene, 240, 135);
  const truth::GroundTruth groundTruth(scene);
  for (const char* depth : {"depth=1", "depth=2"}) {
    for (const char* method : {"method=geometry", "method=camera"}) {
      const Frame frame = renderReflection(request, {method, depth, "shadows=raytraced-shadow"});
      truth::TruthOptions options;
      truth::traceReflectionsOf(frame, options);
      const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, options);
      const auto error = report::reflectionErrorOf(frame, truth);
      ASSERT_TRUE(error.has_value());
      EXPECT_GT(error->mirrorPixels, 4000) << method << depth;
      EXPECT_LT(error->rms, 0.005) << method << depth;
      EXPECT_LE(error->overPercent(), 0.2) << method << depth;
    }
  }
}

// A mirror of no special orientation: a square tilted about two axes,
// standing beside the default scene's objects and facing them.
TEST(PlanarReflection, TiltedMirrorMatchesTheTruth) {
  Scene scene = makeDefaultScene();
  Material mirror;
  mirror.metallicFactor = 1.0f;
  mirror.roughnessFactor = 0.0f;
  scene.materials.push_back(mirror);
  const glm::vec3 n = glm::normalize(glm::vec3(0.35f, 0.4f, 0.85f));
  const glm::vec3 u = glm::normalize(glm::cross(glm::vec3(0, 1, 0), n)), v = glm::cross(n, u);
  const glm::vec3 centre(-1.0f, 2.0f, -5.0f);
  MeshInstance quad;
  quad.name = "tilted_mirror";
  quad.materialIndex = int(scene.materials.size()) - 1;
  for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
    quad.positions.push_back(centre + 3.0f * c.x * u + 1.8f * c.y * v);
  quad.normals.assign(4, n);
  quad.indices = {0, 1, 2, 0, 2, 3};
  quad.updateBounds();
  scene.meshes.push_back(quad);
  scene.updateBounds();
  const FrameRequest request = test::smallRequest(scene, 240, 135);
  const truth::GroundTruth groundTruth(scene);
  for (const char* method : {"method=geometry", "method=camera"}) {
    const Frame frame = renderReflection(request, {method, "shadows=raytraced-shadow"});
    truth::TruthOptions options;
    truth::traceReflectionsOf(frame, options);
    const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, options);
    const auto error = report::reflectionErrorOf(frame, truth);
    ASSERT_TRUE(error.has_value());
    EXPECT_GT(error->mirrorPixels, 800) << method;
    EXPECT_LT(error->rms, 0.005) << method;
    EXPECT_LE(error->overPercent(), 0.2) << method;
  }
}

TEST(PlanarReflection, DepthOneShowsAMirrorInAMirrorUnreflected) {
  // The wall sees the floor tile: at depth 1 the tile shows its own shading
  // there, at depth 2 its reflection, so the two differ on those pixels only.
  const Scene scene = makeMirrorScene();
  const FrameRequest request = test::smallRequest(scene, 160, 90);
  const Frame one = renderReflection(request, {"depth=1", "shadows=unshadowed"});
  const Frame two = renderReflection(request, {"depth=2", "shadows=unshadowed"});
  int64_t changed = 0;
  for (size_t p = 0; p < one.reflection.size(); ++p) changed += one.reflection[p] != two.reflection[p];
  EXPECT_GT(changed, 20);
  EXPECT_LT(changed, 2000);
}

TEST(PlanarReflection, SameForAnyThreadCount) {
  const Scene scene = makeMirrorScene();
  test::expectSameForAnyThreadCount(scene, "planar-reflection", {"depth=2"});
  test::expectSameForAnyThreadCount(scene, "planar-reflection", {"method=camera", "depth=2"});
}

TEST(PlanarReflection, MirrorFloorParameterAddsAMirror) {
  Scene scene = makeDefaultScene();
  const Technique* technique = findTechnique("planar-reflection");
  technique->prepareScene(scene, technique->parse({"mirror_floor=0.5"}));
  ASSERT_NE(scene.findMesh("mirror_floor_added"), nullptr);
  EXPECT_EQ(findMirrors(scene, "", true, "test").size(), 1u);
  Scene other = makeDefaultScene();
  EXPECT_THROW(technique->prepareScene(other, technique->parse({"mirror_floor=-3"})), InputError);
}

}  // namespace
}  // namespace sl
