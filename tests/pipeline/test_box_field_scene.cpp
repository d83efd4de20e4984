// The built-in benchmark scene "boxes" (issue 8): about 250k triangles of
// closed, consistently wound boxes, made the same way every time.
#include "mesh_checks.h"
#include "pipeline/default_scene.h"

#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace sl {
namespace {

// Box corners are sums of float products, distinct boxes at least 0.2 m
// apart: 1e-5 m welds a box's own corners and nothing else.
constexpr float kWeldQuantum = 1e-5f;

TEST(BoxFieldScene, HasAboutAQuarterMillionTriangles) {
  const Scene scene = makeBoxFieldScene();
  EXPECT_GE(scene.triangleCount(), 240000u);
  EXPECT_LE(scene.triangleCount(), 260000u);
  ASSERT_EQ(scene.cameras.size(), 1u);
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.lights[0].type, Light::Type::Directional);
}

// Every edge is shared by exactly two triangles running it in opposite
// directions, and every box is counter-clockwise seen from outside.
TEST(BoxFieldScene, EveryMeshIsClosedAndOutwardWound) {
  const Scene scene = makeBoxFieldScene();
  for (const MeshInstance& mesh : scene.meshes) {
    const test::EdgeReport edges = test::weldedEdges(mesh, kWeldQuantum);
    EXPECT_TRUE(edges.closed()) << mesh.name << ": boundary " << edges.boundary << ", non-manifold "
                                << edges.nonManifold << ", inconsistent " << edges.inconsistent;
    EXPECT_EQ(edges.edges, mesh.triangleCount() * 3 / 2) << mesh.name;
    EXPECT_GT(test::signedVolume(mesh), 0.0) << mesh.name;
  }
}

// Each box of 8 corners stands on the ground (y = 0) within 0.5 m of its
// centre along x and z, its centre 1 m from the next: no two boxes touch
// (the weld quantum relies on it).
TEST(BoxFieldScene, BoxesStandOnTheGroundInTheirOwnCells) {
  const Scene scene = makeBoxFieldScene();
  const MeshInstance& ground = *scene.findMesh("ground");
  EXPECT_EQ(ground.boundsMax.y, 0.0f);
  for (const MeshInstance& mesh : scene.meshes) {
    if (&mesh == &ground) continue;
    ASSERT_EQ(mesh.positions.size() % 8, 0u) << mesh.name;
    glm::vec3 previousCentre(0.0f);
    for (size_t box = 0; box < mesh.positions.size(); box += 8) {
      glm::vec3 lo(1e9f), hi(-1e9f);
      for (size_t c = box; c < box + 8; ++c) {
        lo = glm::min(lo, mesh.positions[c]);
        hi = glm::max(hi, mesh.positions[c]);
      }
      EXPECT_NEAR(lo.y, 0.0f, 1e-6f) << mesh.name << " box " << box / 8;
      // The box's centre is its corners' box's centre (a box turned about
      // +Y is symmetric about it); a row's centres are 1 m apart along x.
      const glm::vec3 centre = 0.5f * (lo + hi);
      EXPECT_LT(hi.x - centre.x, 0.5f) << mesh.name << " box " << box / 8;
      EXPECT_LT(hi.z - centre.z, 0.5f) << mesh.name << " box " << box / 8;
      if (box > 0) {
        EXPECT_NEAR(centre.x - previousCentre.x, 1.0f, 1e-4f) << mesh.name << " box " << box / 8;
        EXPECT_NEAR(centre.z, previousCentre.z, 1e-4f) << mesh.name << " box " << box / 8;
      }
      previousCentre = centre;
      EXPECT_GE(lo.x, ground.boundsMin.x);
      EXPECT_LE(hi.x, ground.boundsMax.x);
      EXPECT_GE(lo.z, ground.boundsMin.z);
      EXPECT_LE(hi.z, ground.boundsMax.z);
    }
  }
}


// "boxes:N" (the scaling study's sweep): about N triangles, whole closed
// boxes; out-of-range or malformed counts are no scene.
TEST(BoxFieldScene, SizedByTriangleCount) {
  for (const int64_t wanted : {24, 10000, 40000, 1000000}) {
    const std::optional<Scene> scene = makeBuiltinScene("boxes:" + std::to_string(wanted));
    ASSERT_TRUE(scene) << wanted;
    // The grid is near-square: rows are rounded, so up to half a row of
    // boxes (sqrt(N / 12) / 2 boxes of 12 triangles) more or fewer; 2 % of
    // N plus 40 boxes holds that for every N here.
    const double got = double(scene->triangleCount());
    EXPECT_NEAR(got, double(wanted), 0.02 * double(wanted) + 12 * 40) << wanted;
    EXPECT_EQ(scene->triangleCount() % 12, 0u);
  }
  const std::optional<Scene> small = makeBuiltinScene("boxes:1000");
  ASSERT_TRUE(small);
  for (const MeshInstance& mesh : small->meshes) EXPECT_TRUE(test::weldedEdges(mesh, kWeldQuantum).closed());
  for (const char* bad : {"boxes:", "boxes:23", "boxes:16000001", "boxes:12x", "boxes:-5", "boxes:1e6"})
    EXPECT_FALSE(makeBuiltinScene(bad)) << bad;
}

}  // namespace
}  // namespace sl
