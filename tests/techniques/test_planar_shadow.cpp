// planar-shadow: the projection's mathematics, then the technique on the
// default scene judged against exact CPU shadow rays.
#include <cstring>

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "techniques/planar_shadow.h"
#include "technique_test_util.h"

namespace sl {
namespace {

TEST(PlanarProjection, ProjectsOntoThePlaneAlongTheLightRay) {
  const glm::vec4 plane(0.3f, 0.9f, 0.1f, -0.5f);  // not normalised on purpose
  const glm::vec4 light(2.0f, 6.0f, -1.0f, 1.0f);
  const glm::mat4 m = planarProjection(plane, light);
  for (const glm::vec3 p : {glm::vec3(0.5f, 2.0f, 0.3f), glm::vec3(-1.0f, 1.0f, 2.0f), glm::vec3(3.0f, 0.7f, -2.0f)}) {
    const glm::vec4 h = m * glm::vec4(p, 1.0f);
    const glm::vec3 q = glm::vec3(h) / h.w;
    EXPECT_NEAR(glm::dot(plane, glm::vec4(q, 1.0f)), 0.0f, 1e-4f);
    // q, p and the light are collinear.
    const glm::vec3 toLight = glm::vec3(light) - p, toQ = q - p;
    EXPECT_NEAR(glm::length(glm::cross(toLight, toQ)) / (glm::length(toLight) * glm::length(toQ)), 0.0f, 1e-4f);
  }
}

TEST(PlanarProjection, DirectionalLightProjectsAlongItsDirection) {
  const glm::vec4 plane(0, 1, 0, 0);
  const glm::vec3 direction = glm::normalize(glm::vec3(1.0f, -2.0f, 0.5f));
  const glm::mat4 m = planarProjection(plane, glm::vec4(-direction, 0.0f));
  const glm::vec3 p(1.0f, 4.0f, -1.0f);
  const glm::vec4 h = m * glm::vec4(p, 1.0f);
  const glm::vec3 q = glm::vec3(h) / h.w;
  const glm::vec3 expected = p + direction * (p.y / -direction.y);
  EXPECT_NEAR(glm::distance(q, expected), 0.0f, 1e-5f);
}

TEST(PlaneOfMesh, GroundOfTheDefaultSceneIsTheYZeroPlane) {
  const Scene scene = makeDefaultScene();
  const MeshInstance* ground = scene.findMesh("ground");
  ASSERT_NE(ground, nullptr);
  const auto plane = planeOfMesh(*ground);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->y, 1.0f, 1e-6f);
  EXPECT_NEAR(plane->w, -ground->boundsMin.y, 1e-5f);
}

// Every receiver pixel away from a shadow boundary agrees with the exact
// shadow ray: a rasterised projection can differ only within a pixel of the
// boundary of the shadow it draws.
TEST(PlanarShadow, MatchesShadowRaysOnTheReceiverAwayFromBoundaries) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const FrameRequest request = test::smallRequest(scene);
  RenderContext context({2, 16});
  const Technique* technique = findTechnique("planar-shadow");
  ASSERT_NE(technique, nullptr);
  const Frame frame = technique->render(context, request, technique->parse());
  const int ground = int(scene.findMesh("ground") - scene.meshes.data());
  const int lights = frame.lightCount;
  ASSERT_GT(lights, 0);
  int judged = 0, shadowed = 0;
  for (int l = 0; l < lights; ++l) {
    std::vector<int> truth(size_t(frame.width) * frame.height, -1);
    for (int y = 0; y < frame.height; ++y)
      for (int x = 0; x < frame.width; ++x) {
        const size_t p = size_t(y) * frame.width + x;
        if (frame.meshId[p] != ground) continue;
        truth[p] = test::occluded(scene, glm::vec3(frame.position[p]), request.lights[size_t(l)], ground) ? 0 : 1;
      }
    for (int y = 1; y + 1 < frame.height; ++y)
      for (int x = 1; x + 1 < frame.width; ++x) {
        const size_t p = size_t(y) * frame.width + x;
        if (truth[p] < 0) continue;
        bool uniform = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) uniform &= truth[p + dy * frame.width + dx] == truth[p];
        if (!uniform) continue;
        ++judged;
        shadowed += truth[p] == 0;
        EXPECT_EQ(frame.visibility[p * lights + size_t(l)], float(truth[p])) << "pixel " << x << "," << y << " light " << l;
      }
  }
  EXPECT_GT(judged, 500);
  EXPECT_GT(shadowed, 20) << "the default scene should cast shadows on its ground";
}

TEST(PlanarShadow, OverlappingProjectionsDarkenOnce) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  RenderContext context({1, 64});
  const Technique* technique = findTechnique("planar-shadow");
  const Frame frame = technique->render(context, test::smallRequest(scene), technique->parse());
  for (const uint8_t s : frame.stencil) EXPECT_LE(s, 2) << "a pixel was darkened more than once";
}

TEST(PlanarShadow, AddsAFloorWhenTheSceneHasNone) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  // Remove the ground: without a floor the technique refuses to render;
  // prepareScene adds one to the scene, and the technique shadows it.
  scene.meshes.erase(scene.meshes.begin() + (scene.findMesh("ground") - scene.meshes.data()));
  scene.updateBounds();
  const Technique* technique = findTechnique("planar-shadow");
  RenderContext context({2, 64});
  EXPECT_THROW(technique->render(context, test::smallRequest(scene), technique->parse()), InputError);
  technique->prepareScene(scene, technique->parse());
  const MeshInstance* floor = scene.findMesh("planar_shadow_floor");
  ASSERT_NE(floor, nullptr);
  const int floorId = int(floor - scene.meshes.data());
  const Frame frame = technique->render(context, test::smallRequest(scene), technique->parse());
  int floorPixels = 0, shadowedFloor = 0;
  for (size_t p = 0; p < frame.meshId.size(); ++p) {
    if (frame.meshId[p] != floorId) continue;
    ++floorPixels;
    shadowedFloor += frame.visibility[p * frame.lightCount] == 0.0f;
  }
  EXPECT_GT(floorPixels, 100);
  EXPECT_GT(shadowedFloor, 10);
}

TEST(PlanarShadow, RefusesAnUnknownOrNonPlanarReceiver) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  RenderContext context({1, 64});
  const Technique* technique = findTechnique("planar-shadow");
  const auto request = test::smallRequest(scene, 16, 16);
  EXPECT_THROW(technique->render(context, request, technique->parse({"plane=nothing"})),
               InputError);
  // The sphere is not planar.
  std::string curved;
  for (const MeshInstance& mesh : scene.meshes)
    if (!planeOfMesh(mesh)) curved = mesh.name;
  ASSERT_FALSE(curved.empty());
  EXPECT_THROW(technique->render(context, request, technique->parse({"plane=" + curved})),
               InputError);
}

TEST(PlanarShadow, IdenticalForEveryThreadCountAndTileSize) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("planar-shadow");
  const auto request = test::smallRequest(scene, 160, 100);
  RenderContext reference({1, 64});
  const Frame expected = technique->render(reference, request, technique->parse());
  for (const auto& [threads, tile] : {std::pair{2, 8}, {3, 16}, {8, 32}}) {
    RenderContext context({threads, tile});
    const Frame frame = technique->render(context, request, technique->parse());
    EXPECT_EQ(0, std::memcmp(frame.color.data(), expected.color.data(), expected.color.size() * sizeof(glm::vec4)));
    EXPECT_EQ(frame.stencil, expected.stencil);
    EXPECT_EQ(frame.depth, expected.depth);
    EXPECT_EQ(frame.visibility, expected.visibility);
  }
}

}  // namespace
}  // namespace sl
