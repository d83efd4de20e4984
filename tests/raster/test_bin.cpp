// Stage 4's tile grid: the tile of a pixel by a multiply and a shift, which
// must be the integer division it replaces for every tile size a Rasterizer
// accepts and every pixel of the largest framebuffer.
#include <gtest/gtest.h>

#include "raster/conventions.h"
#include "raster/stage4_bin.h"

namespace sl::raster::test {
namespace {

TEST(TileGrid, TileOfAPixelIsTheExactQuotient) {
  for (int size = kMinTileSize; size <= kMaxTileSize; size += 8) {
    const TileGrid grid = makeTileGrid(kMaxFramebufferSide, kMaxFramebufferSide, size);
    for (int pixel = 0; pixel < kMaxFramebufferSide; ++pixel) {
      ASSERT_EQ(grid.tileOf(pixel), pixel / size) << "pixel " << pixel << ", tiles of " << size;
    }
    EXPECT_EQ(grid.tilesX, (kMaxFramebufferSide + size - 1) / size);
  }
}

}  // namespace
}  // namespace sl::raster::test
