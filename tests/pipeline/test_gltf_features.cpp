// glTF loading of small hand-made assets with known answers.
#include "gltf_fixture.h"
#include "mesh_checks.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"
#include "pipeline/image_io.h"
#include "pipeline/passes.h"
#include "raster/rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

namespace sl {
namespace {

using nlohmann::json;
using test::GltfBuilder;
using test::TempDir;

// Positions go through one double transform and a float cast.
constexpr float kEps = 1e-5f;

bool logHas(const Scene& scene, const std::string& text) {
  return std::any_of(scene.log.begin(), scene.log.end(),
                     [&](const std::string& line) { return line.find(text) != std::string::npos; });
}

Scene load(const GltfBuilder& asset) {
  TempDir dir;
  return loadGltf(asset.writeGltf(dir.path(), "asset"));
}

TEST(GltfFeatures, QuadLoadsAsGltfAndGlb) {
  TempDir dir;
  const GltfBuilder asset = test::quadAsset();
  for (const auto& file : {asset.writeGltf(dir.path(), "quad"), asset.writeGlb(dir.path(), "quad")}) {
    const Scene scene = loadGltf(file);
    ASSERT_EQ(scene.meshes.size(), 1u) << file;
    const MeshInstance& quad = scene.meshes[0];
    EXPECT_EQ(quad.name, "quad");
    EXPECT_EQ(quad.triangleCount(), 2u);
    EXPECT_EQ(quad.materialIndex, -1);
    EXPECT_FALSE(quad.hasFlatNormals);
    EXPECT_TRUE(quad.texcoords.empty());
    EXPECT_EQ(scene.boundsMin, glm::vec3(-1, 0, -1));
    EXPECT_EQ(scene.boundsMax, glm::vec3(1, 0, 1));
    EXPECT_TRUE(scene.cameras.empty());
    EXPECT_TRUE(scene.lights.empty());
  }
}

TEST(GltfFeatures, NodeTransformsComposeParentToChild) {
  GltfBuilder asset = test::quadAsset();
  // Parent translates by (10, 0, 0); child (the quad) scales by 2 and turns
  // 90 degrees about +Y, which maps +X to -Z.
  json& child = asset.json()["nodes"][0];
  child["scale"] = {2, 2, 2};
  child["rotation"] = {0, std::sqrt(0.5), 0, std::sqrt(0.5)};
  asset.node({{"name", "parent"}, {"translation", {10, 0, 0}}, {"children", {0}}});
  asset.scene({1});
  const Scene scene = load(asset);
  ASSERT_EQ(scene.meshes.size(), 1u);
  const MeshInstance& quad = scene.meshes[0];
  // Vertex (1, 0, 1) -> scale (2, 0, 2) -> rotate (2, 0, -2) -> translate (12, 0, -2).
  EXPECT_NEAR(quad.positions[2].x, 12.0f, kEps);
  EXPECT_NEAR(quad.positions[2].z, -2.0f, kEps);
  EXPECT_NEAR(quad.normals[0].y, 1.0f, kEps);
}

TEST(GltfFeatures, MatrixAndTrsGiveTheSameResult) {
  GltfBuilder trs = test::cubeAsset({{"translation", {1, 2, 3}}, {"scale", {2, 3, 4}}});
  GltfBuilder matrix = test::cubeAsset({{"matrix", {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 1, 2, 3, 1}}});
  EXPECT_EQ(load(trs).meshes[0].positions, load(matrix).meshes[0].positions);
}

// glTF 2.0 §3.7.4: a negative determinant makes front faces clockwise; the
// loader swaps corners so that the instance is counter-clockwise again.
TEST(GltfFeatures, MirroringTransformKeepsFrontFacesCounterClockwise) {
  for (bool withNormals : {true, false}) {
    for (const json& mirror : {json{{"scale", {-1, 1, 1}}}, json{{"scale", {1, -2, 1}}},
                               json{{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}}}}) {
      const Scene scene = load(test::cubeAsset(mirror, withNormals));
      const MeshInstance& cube = scene.meshes[0];
      EXPECT_GT(test::signedVolume(cube), 0.0) << mirror;
      EXPECT_TRUE(test::weldedEdges(cube, 1e-5f).closed()) << mirror;
      // Normals point away from the centre, which is the origin.
      for (size_t t = 0; t < cube.indices.size(); t += 3) {
        const glm::vec3 centroid = (cube.positions[cube.indices[t]] + cube.positions[cube.indices[t + 1]] +
                                    cube.positions[cube.indices[t + 2]]) /
                                   3.0f;
        EXPECT_GT(glm::dot(cube.normals[cube.indices[t]], centroid), 0.0f) << mirror;
      }
    }
  }
}

TEST(GltfFeatures, MissingNormalsGiveFlatNormalsOnUnindexedVertices) {
  const Scene scene = load(test::cubeAsset({{"rotation", {0.2, 0.3, 0.1, 0.927}}}, false));
  const MeshInstance& cube = scene.meshes[0];
  EXPECT_TRUE(cube.hasFlatNormals);
  ASSERT_EQ(cube.positions.size(), 36u);  // three own vertices per triangle
  ASSERT_EQ(cube.normals.size(), 36u);
  for (size_t i = 0; i < cube.indices.size(); ++i) EXPECT_EQ(cube.indices[i], i);
  for (size_t t = 0; t < 36; t += 3) {
    const glm::vec3 n = cube.normals[t];
    EXPECT_NEAR(glm::length(n), 1.0f, kEps);
    EXPECT_EQ(n, cube.normals[t + 1]);
    EXPECT_NEAR(glm::dot(n, cube.positions[t + 1] - cube.positions[t]), 0.0f, kEps);
    EXPECT_NEAR(glm::dot(n, cube.positions[t + 2] - cube.positions[t]), 0.0f, kEps);
  }
  EXPECT_GT(test::signedVolume(cube), 0.0);
  EXPECT_TRUE(logHas(scene, "flat normals"));
  // The indexed positions stay for positions-only passes: 24 vertices (four a
  // face), and through them every triangle's corners, in order, bit for bit.
  const MeshInstance::PositionStream stream = cube.positionStream();
  ASSERT_EQ(stream.positions.size(), 24u);
  ASSERT_EQ(stream.indices.size(), cube.indices.size());
  for (size_t k = 0; k < cube.indices.size(); ++k) {
    ASSERT_LT(stream.indices[k], stream.positions.size());
    EXPECT_EQ(stream.positions[stream.indices[k]], cube.positions[k]) << "corner " << k;
  }
}

TEST(GltfFeatures, GivenNormalsShareTheirVerticesWithPositionsOnlyPasses) {
  const Scene scene = load(test::cubeAsset({}, true));
  const MeshInstance& cube = scene.meshes[0];
  EXPECT_FALSE(cube.hasFlatNormals);
  EXPECT_TRUE(cube.sharedPositions.empty());
  const MeshInstance::PositionStream stream = cube.positionStream();
  EXPECT_EQ(stream.positions.data(), cube.positions.data());
  EXPECT_EQ(stream.indices.data(), cube.indices.data());
  EXPECT_EQ(stream.indices.size(), 36u);
}

TEST(GltfFeatures, FlatNormalsAfterDroppedTrianglesKeepNoPositionStream) {
  GltfBuilder asset = test::cubeAsset({}, false);
  // Vertex 0 (two triangles of the first face) made NaN in the buffer: the
  // indexed positions would keep it, unused, so none are kept.
  const float nan = std::nanf("");
  std::memcpy(asset.bin().data(), &nan, sizeof nan);
  const Scene scene = load(asset);
  const MeshInstance& cube = scene.meshes[0];
  ASSERT_EQ(cube.triangleCount(), 10u);
  EXPECT_TRUE(cube.hasFlatNormals);
  EXPECT_TRUE(cube.sharedPositions.empty());
  EXPECT_EQ(cube.positionStream().positions.data(), cube.positions.data());
}

TEST(GltfFeatures, DepthPassOverThePositionStreamDrawsTheSameMap) {
  // A depth-only pass of the flat-normal cube from its 24 indexed positions,
  // and from its 36 un-indexed corners: the same triangles, the same bits.
  const Scene scene = load(test::cubeAsset({{"rotation", {0.2, 0.3, 0.1, 0.927}}}, false));
  Scene unindexed = scene;
  unindexed.meshes[0].sharedPositions.clear();
  unindexed.meshes[0].sharedIndices.clear();
  ASSERT_EQ(scene.meshes[0].positionStream().positions.size(), 24u);
  ASSERT_EQ(unindexed.meshes[0].positionStream().positions.size(), 36u);
  const glm::mat4 clipFromWorld = glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, -2.0f, 2.0f);
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  auto depthMap = [&](const Scene& s) {
    raster::Rasterizer rasterizer(raster::RasterConfig{1, raster::kDefaultTileSize});
    raster::Framebuffer target({64, 64, 0, true, false});
    rasterizer.clear(target, {});
    drawDepthOnly(rasterizer, target, makeDrawList(s), clipFromWorld, state);
    return std::vector<float>(target.depth().begin(), target.depth().end());
  };
  const std::vector<float> shared = depthMap(scene), corners = depthMap(unindexed);
  EXPECT_LT(*std::min_element(shared.begin(), shared.end()), 1.0f);  // the cube covers pixels
  EXPECT_EQ(shared, corners);
}

TEST(GltfFeatures, DegenerateTriangleGetsUpNormal) {
  GltfBuilder asset;
  const int position = asset.positions({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});  // collinear
  asset.mesh({{"attributes", {{"POSITION", position}}}});
  asset.node({{"mesh", 0}});
  asset.scene({0});
  const Scene scene = load(asset);
  EXPECT_EQ(scene.meshes[0].normals[0], glm::vec3(0, 1, 0));
  EXPECT_EQ(scene.meshes[0].name, "mesh0");  // no node or mesh name
}

TEST(GltfFeatures, StripsAndFansBecomeCounterClockwiseLists) {
  // Strip A B C D and fan A B D C both cover the quad, facing +Y.
  const glm::vec3 a(-1, 0, -1), b(-1, 0, 1), c(1, 0, -1), d(1, 0, 1);
  for (auto [mode, order] :
       {std::pair{5, std::vector<glm::vec3>{a, b, c, d}}, std::pair{6, std::vector<glm::vec3>{a, b, d, c}}}) {
    GltfBuilder asset;
    asset.mesh({{"attributes", {{"POSITION", asset.positions(order)}}}, {"mode", mode}});
    asset.node({{"mesh", 0}});
    asset.scene({0});
    const MeshInstance mesh = load(asset).meshes[0];
    EXPECT_EQ(mesh.triangleCount(), 2u) << mode;
    for (const glm::vec3& n : mesh.normals) EXPECT_EQ(n, glm::vec3(0, 1, 0)) << mode;
  }
}

TEST(GltfFeatures, NonFinitePositionDropsItsTriangles) {
  GltfBuilder asset = test::quadAsset();
  // Overwrite vertex 3 (used only by triangle 0 2 3) with NaN in the buffer.
  const float nan = std::nanf("");
  std::memcpy(asset.bin().data() + 3 * sizeof(glm::vec3), &nan, sizeof nan);
  const Scene scene = load(asset);
  ASSERT_EQ(scene.triangleCount(), 1u);
  for (const glm::vec3& p : scene.meshes[0].positions)
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  EXPECT_EQ(scene.meshes[0].positions.size(), 3u);  // the unused vertex is gone
  EXPECT_TRUE(logHas(scene, "skipped 1 triangles with non-finite positions"));
}

TEST(GltfFeatures, SparseAccessorSubstitutesElements) {
  GltfBuilder asset = test::quadAsset();
  const uint16_t index = 2;
  const glm::vec3 value(1, 5, 1);
  const int indexView = asset.bufferView(&index, sizeof index);
  const int valueView = asset.bufferView(&value, sizeof value);
  asset.json()["accessors"][0]["sparse"] = {{"count", 1},
                                            {"indices", {{"bufferView", indexView}, {"componentType", 5123}}},
                                            {"values", {{"bufferView", valueView}}}};
  const Scene scene = load(asset);
  EXPECT_EQ(scene.meshes[0].positions[2], value);
  EXPECT_EQ(scene.boundsMax.y, 5.0f);
}

TEST(GltfFeatures, MeshUsedByTwoNodesGivesTwoInstances) {
  GltfBuilder asset = test::quadAsset();
  asset.node({{"name", "copy"}, {"mesh", 0}, {"translation", {0, 3, 0}}});
  asset.scene({0, 1});
  const Scene scene = load(asset);
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.triangleCount(), 4u);
  EXPECT_EQ(scene.findMesh("copy")->boundsMin.y, 3.0f);
}

TEST(GltfFeatures, SceneSelectionAndRootsWithoutScenes) {
  GltfBuilder asset = test::quadAsset();
  asset.node({{"name", "other"}, {"mesh", 0}, {"translation", {0, 7, 0}}});
  asset.json()["scenes"] = json::array({{{"nodes", {0}}}, {{"nodes", {1}}}});
  asset.json()["scene"] = 1;
  Scene scene = load(asset);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].name, "other");

  asset.json().erase("scenes");
  asset.json().erase("scene");
  scene = load(asset);
  EXPECT_EQ(scene.meshes.size(), 2u);
  EXPECT_TRUE(logHas(scene, "no scenes in file: drawing all 2 root nodes"));
}

TEST(GltfFeatures, CamerasAndPunctualLightsFollowTheirNodes) {
  GltfBuilder asset = test::quadAsset();
  json& doc = asset.json();
  doc["cameras"] = {
      {{"name", "main"}, {"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}},
      {{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}}};
  doc["extensionsUsed"] = {"KHR_lights_punctual"};
  doc["extensions"]["KHR_lights_punctual"]["lights"] = {{{"name", "spot"},
                                                         {"type", "spot"},
                                                         {"color", {1, 0.5, 0.25}},
                                                         {"intensity", 20},
                                                         {"range", 30},
                                                         {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
                                                        {{"type", "directional"}}};
  asset.node({{"camera", 0}, {"translation", {0, 2, 10}}});
  asset.node({{"camera", 1}});
  // Turned -90 degrees about +X: local -Z becomes world -Y (straight down).
  asset.node({{"translation", {1, 4, 0}},
              {"rotation", {-std::sqrt(0.5), 0, 0, std::sqrt(0.5)}},
              {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  asset.node({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
  asset.scene({0, 1, 2, 3, 4});
  const Scene scene = load(asset);

  ASSERT_EQ(scene.cameras.size(), 1u);  // the orthographic one is skipped
  EXPECT_TRUE(logHas(scene, "orthographic"));
  const Camera& camera = scene.cameras[0];
  EXPECT_EQ(camera.source, "gltf:main");
  EXPECT_EQ(camera.eye, glm::vec3(0, 2, 10));
  EXPECT_EQ(camera.target, glm::vec3(0, 2, 9));
  EXPECT_NEAR(camera.fovYDegrees, 0.8f * 180.0f / 3.14159265f, 1e-4f);
  EXPECT_FLOAT_EQ(camera.nearPlane, 0.1f);
  EXPECT_TRUE(std::isinf(camera.farPlane));  // zfar absent: infinite projection

  ASSERT_EQ(scene.lights.size(), 2u);
  const Light& spot = scene.lights[0];
  EXPECT_EQ(spot.type, Light::Type::Spot);
  EXPECT_EQ(spot.name, "spot");
  EXPECT_EQ(spot.position, glm::vec3(1, 4, 0));
  EXPECT_NEAR(spot.direction.y, -1.0f, kEps);
  EXPECT_EQ(spot.color, glm::vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(spot.intensity, 20.0f);
  EXPECT_EQ(spot.range, 30.0f);
  EXPECT_FLOAT_EQ(spot.innerConeAngle, 0.2f);
  EXPECT_FLOAT_EQ(spot.outerConeAngle, 0.5f);
  const Light& sun = scene.lights[1];
  EXPECT_EQ(sun.type, Light::Type::Directional);
  EXPECT_EQ(sun.direction, glm::vec3(0, 0, -1));  // default: down local -Z
  EXPECT_TRUE(std::isinf(sun.range));
  EXPECT_EQ(sun.intensity, 1.0f);
}

TEST(GltfFeatures, MaterialsAndBaseColorTexturesAreDecodedToLinear) {
  TempDir dir;
  // A 2 x 1 PNG: sRGB 188 grey (linear about 0.5) with alpha 128, and red.
  writePng(dir.path() / "tex.png", ImageRgba8{2, 1, {188, 188, 188, 128, 255, 0, 0, 255}});
  const std::vector<uint8_t> png = test::readBytes(dir.path() / "tex.png");

  for (bool inBufferView : {false, true}) {
    GltfBuilder asset = test::quadAsset();
    json& doc = asset.json();
    if (inBufferView)
      doc["images"] = {{{"bufferView", asset.bufferView(png.data(), png.size())}, {"mimeType", "image/png"}}};
    else
      doc["images"] = {{{"uri", "data:image/png;base64," + test::base64(png)}}};
    doc["textures"] = {{{"source", 0}}};
    doc["materials"] = {
        {{"name", "leaf"},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {1, 0.5, 1, 1}}, {"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.25}}},
         {"alphaMode", "MASK"},
         {"alphaCutoff", 0.3},
         {"doubleSided", true},
         {"extensions", {{"KHR_materials_sheen", json::object()}}}}};
    doc["extensionsUsed"] = {"KHR_materials_sheen"};
    doc["extensionsRequired"] = {"KHR_materials_sheen"};  // accepted, and ignored
    doc["meshes"][0]["primitives"][0]["material"] = 0;
    const Scene scene = load(asset);

    ASSERT_EQ(scene.materials.size(), 1u);
    const Material& m = scene.materials[0];
    EXPECT_EQ(m.name, "leaf");
    EXPECT_EQ(m.baseColorFactor, glm::vec4(1, 0.5f, 1, 1));
    EXPECT_EQ(m.alphaMode, Material::AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_TRUE(m.doubleSided);
    EXPECT_EQ(m.metallicFactor, 0.25f);
    EXPECT_EQ(m.roughnessFactor, 1.0f);
    ASSERT_EQ(m.baseColorTexture, 0);
    ASSERT_EQ(scene.textures.size(), 1u);
    const Texture& t = scene.textures[0];
    ASSERT_EQ(t.width, 2);
    ASSERT_EQ(t.height, 1);
    EXPECT_FLOAT_EQ(t.texel(0, 0).r, srgb8ToLinear(188));  // RGB decoded from sRGB
    EXPECT_FLOAT_EQ(t.texel(0, 0).a, 128.0f / 255.0f);     // alpha stays linear
    EXPECT_EQ(t.texel(1, 0), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(scene.meshes[0].materialIndex, 0);
    EXPECT_TRUE(logHas(scene, "KHR_materials_sheen"));
  }
}

// glTF 2.0 §3.7.3.2: the skinned mesh node's own transform is ignored.
TEST(GltfFeatures, SkinnedMeshIgnoresItsNodeTransform) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["nodes"][0]["translation"] = {0, 100, 0};
  asset.json()["nodes"][0]["skin"] = 0;
  asset.node({{"name", "joint"}});
  asset.json()["skins"] = {{{"joints", {1}}}};
  asset.scene({0, 1});
  const Scene scene = load(asset);
  EXPECT_EQ(scene.boundsMax.y, 0.0f);
  EXPECT_TRUE(logHas(scene, "skinned"));
}

TEST(GltfFeatures, PointsAndLinesAreSkippedAndCounted) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 0}});
  asset.json()["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 1}});
  const Scene scene = load(asset);
  EXPECT_EQ(scene.meshes.size(), 1u);
  EXPECT_TRUE(logHas(scene, "skipped 2 POINTS/LINES primitives"));
}

}  // namespace
}  // namespace sl
