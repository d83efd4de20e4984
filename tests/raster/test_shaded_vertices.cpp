// Stage 1's post-transform buffer keeps of each vertex only what the later
// stages read: the clip position, the clip distances when a user plane is on,
// and the draw's varyings. Loading gives the vertex back as the shader wrote
// those parts, the rest as VertexOut's defaults.
#include <gtest/gtest.h>

#include "raster/stage1_vertex.h"

namespace sl::raster::test {
namespace {

VertexOut vertexNumber(uint32_t i) {
  VertexOut v;
  v.clip = glm::vec4(float(i), -float(i), 0.5f * float(i), 1.0f + float(i));
  for (int k = 0; k < kMaxClipPlanes; ++k) v.clipDistance[size_t(k)] = float(100 * i + uint32_t(k));
  for (int k = 0; k < kMaxVaryings; ++k) v.varyings[size_t(k)] = float(1000 * i + uint32_t(k)) + 0.25f;
  return v;
}

void expectRoundTrip(bool clipDistances, int varyingCount) {
  constexpr uint32_t kCount = 37;
  ShadedVertices shaded;
  shaded.reset(kCount, clipDistances, varyingCount);
  ASSERT_EQ(shaded.size(), kCount);
  for (uint32_t i = kCount; i-- > 0;) shaded.store(i, vertexNumber(i));  // any order
  const VertexOut defaults{};
  for (uint32_t i = 0; i < kCount; ++i) {
    const VertexOut written = vertexNumber(i);
    VertexOut loaded = vertexNumber(kCount + 5);  // loading replaces every field
    shaded.load(i, loaded);
    EXPECT_EQ(loaded.clip, written.clip) << "vertex " << i;
    for (int k = 0; k < kMaxClipPlanes; ++k)
      EXPECT_EQ(loaded.clipDistance[size_t(k)], clipDistances ? written.clipDistance[size_t(k)] : 0.0f);
    for (int k = 0; k < kMaxVaryings; ++k) {
      const float expected = k < varyingCount ? written.varyings[size_t(k)] : defaults.varyings[size_t(k)];
      EXPECT_EQ(loaded.varyings[size_t(k)], expected) << "vertex " << i << ", varying " << k;
    }
    const float* varyings = shaded.varyings(i);
    for (int k = 0; k < varyingCount; ++k) EXPECT_EQ(varyings[k], written.varyings[size_t(k)]);
  }
}

TEST(ShadedVertices, KeepsClipPositionsAlone) { expectRoundTrip(false, 0); }
TEST(ShadedVertices, KeepsClipDistancesWhenAPlaneIsOn) { expectRoundTrip(true, 0); }
TEST(ShadedVertices, KeepsTheDrawsVaryings) { expectRoundTrip(false, 3); }
TEST(ShadedVertices, KeepsEverythingAtOnce) { expectRoundTrip(true, kMaxVaryings); }

// A reused buffer takes the layout of its latest draw.
TEST(ShadedVertices, ResetChangesTheLayout) {
  ShadedVertices shaded;
  shaded.reset(4, true, kMaxVaryings);
  for (uint32_t i = 0; i < 4; ++i) shaded.store(i, vertexNumber(i));
  shaded.reset(9, false, 2);
  for (uint32_t i = 0; i < 9; ++i) shaded.store(i, vertexNumber(i));
  VertexOut loaded;
  shaded.load(8, loaded);
  EXPECT_EQ(loaded.clip, vertexNumber(8).clip);
  EXPECT_EQ(loaded.varyings[1], vertexNumber(8).varyings[1]);
  EXPECT_EQ(loaded.clipDistance[0], 0.0f);
  EXPECT_EQ(loaded.varyings[2], 0.0f);
}

}  // namespace
}  // namespace sl::raster::test
