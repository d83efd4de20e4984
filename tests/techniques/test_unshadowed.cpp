// unshadowed and the shared passes: parameters, registry, shading values.
#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "technique_test_util.h"

namespace sl {
namespace {

TEST(Registry, ListsTheFoundationTechniques) {
  EXPECT_NE(findTechnique("unshadowed"), nullptr);
  EXPECT_NE(findTechnique("planar-shadow"), nullptr);
  EXPECT_EQ(findTechnique("no-such-technique"), nullptr);
}

TEST(ParameterSet, RejectsUnknownKeysAndMalformedItems) {
  const std::vector<TechniqueParameter> declared = {{"bias", "0.5", "world units", ""}};
  EXPECT_THROW(ParameterSet({"size=3"}, declared, "t"), InputError);
  EXPECT_THROW(ParameterSet({"bias"}, declared, "t"), InputError);
  EXPECT_THROW(ParameterSet({"=3"}, declared, "t"), InputError);
  const ParameterSet defaults({}, declared, "t");
  EXPECT_FLOAT_EQ(defaults.number("bias"), 0.5f);
  const ParameterSet set({"bias=0.25"}, declared, "t");
  EXPECT_FLOAT_EQ(set.number("bias"), 0.25f);
  EXPECT_THROW(ParameterSet({"bias=abc"}, declared, "t").number("bias"), InputError);
  EXPECT_THROW(ParameterSet({"bias=nan"}, declared, "t").number("bias"), InputError);
}

// The ground of the default scene faces +Y: its shaded value is
// albedo * (ambient + (1 - ambient) * mean of the lights' n . l).
TEST(Unshadowed, GroundShadingIsLambertPlusAmbient) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const FrameRequest request = test::smallRequest(scene);
  RenderContext context({2, 32});
  const Frame frame = findTechnique("unshadowed")->render(context, request, findTechnique("unshadowed")->parse());
  const MeshInstance* ground = scene.findMesh("ground");
  const int groundId = int(ground - scene.meshes.data());
  const glm::vec3 albedo(scene.materialOf(*ground).baseColorFactor);
  const ShadingOptions options;
  int checked = 0;
  for (size_t p = 0; p < frame.color.size(); ++p) {
    if (frame.meshId[p] != groundId) continue;
    EXPECT_EQ(frame.visibility[p * frame.lightCount], 1.0f);
    const glm::vec3 pWorld(frame.position[p]);
    float irradiance = options.ambient;
    for (const Light& light : request.lights) {
      irradiance += (1.0f - options.ambient) / float(request.lights.size()) *
                    std::max(0.0f, directionToLight(light, pWorld).y) * spotFactor(light, pWorld);
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(frame.color[p][c], albedo[c] * irradiance, 1e-5f);
    EXPECT_NEAR(frame.normal[p].y, 1.0f, 1e-6f);
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// The G-buffer's world position at a pixel lies on the camera ray through
// that pixel's centre (row 0 at the top, centre at +0.5).
TEST(GBuffer, PositionsLieOnThePixelRays) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const FrameRequest request = test::smallRequest(scene, 80, 60);
  RenderContext context({1, 64});
  const Frame frame = findTechnique("unshadowed")->render(context, request, findTechnique("unshadowed")->parse());
  const float aspect = float(request.width) / float(request.height);
  const glm::mat4 clipFromWorld = request.camera.clipFromView(aspect) * request.camera.viewFromWorld();
  int checked = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const glm::vec4 p = frame.position[size_t(y) * frame.width + x];
      if (p.w == 0.0f) continue;
      const glm::vec4 clip = clipFromWorld * glm::vec4(glm::vec3(p), 1.0f);
      const float px = (clip.x / clip.w * 0.5f + 0.5f) * frame.width;
      const float py = (0.5f - clip.y / clip.w * 0.5f) * frame.height;
      EXPECT_NEAR(px, x + 0.5f, 2e-3f);
      EXPECT_NEAR(py, y + 0.5f, 2e-3f);
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace sl

namespace sl {
namespace {

MeshInstance horizontalQuad(const char* name, float y, float half, int material) {
  MeshInstance quad;
  quad.name = name;
  quad.materialIndex = material;
  // Counter-clockwise seen from above (+Y).
  quad.positions = {{-half, y, -half}, {-half, y, half}, {half, y, half}, {half, y, -half}};
  quad.normals.assign(4, glm::vec3(0, 1, 0));
  quad.indices = {0, 1, 2, 0, 2, 3};
  quad.updateBounds();
  return quad;
}

// A half-transparent red quad over a grey floor: the G-buffer sees the
// floor, and the color is "over" of the lit quad on the lit floor.
TEST(BlendedMaterials, AreDrawnOverTheShadedFrameAndLeftOutOfTheGBuffer) {
  Scene scene;
  Material grey, red;
  grey.baseColorFactor = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  red.baseColorFactor = glm::vec4(1.0f, 0.0f, 0.0f, 0.5f);
  red.alphaMode = Material::AlphaMode::Blend;
  scene.materials = {grey, red};
  scene.meshes = {horizontalQuad("floor", 0.0f, 4.0f, 0), horizontalQuad("glass", 1.0f, 1.0f, 1)};
  scene.updateBounds();
  Camera camera;
  camera.eye = {0.0f, 6.0f, 0.0f};
  camera.up = {0.0f, 0.0f, -1.0f};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.nearPlane = 0.1f;
  camera.farPlane = 100.0f;
  scene.cameras = {camera};
  Light sun;
  sun.type = Light::Type::Directional;
  sun.direction = {0.0f, -1.0f, 0.0f};
  scene.lights = {sun};
  FrameRequest request = test::smallRequest(scene, 32, 32);
  RenderContext context({1, 16});
  const Frame frame = findTechnique("unshadowed")->render(context, request, findTechnique("unshadowed")->parse());
  const size_t centre = 16 * 32 + 16;
  EXPECT_EQ(frame.meshId[centre], 0) << "the G-buffer shows the floor under the glass";
  // Both surfaces face the sun head on: irradiance 1.
  const glm::vec3 floorColor(0.5f), glassColor(1.0f, 0.0f, 0.0f);
  const glm::vec3 expected = 0.5f * glassColor + 0.5f * floorColor;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(frame.color[centre][c], expected[c], 1e-5f);
  // A corner pixel sees the floor alone.
  const size_t corner = 2 * 32 + 2;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(frame.color[corner][c], floorColor[c], 1e-5f);
}

}  // namespace
}  // namespace sl
