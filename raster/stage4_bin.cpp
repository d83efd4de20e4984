#include "raster/stage4_bin.h"

#include <algorithm>

namespace sl::raster {

TileGrid makeTileGrid(int width, int height, int tileSize) {
  TileGrid grid;
  grid.tileSize = tileSize;
  grid.width = width;
  grid.height = height;
  grid.tilesX = (width + tileSize - 1) / tileSize;
  grid.tilesY = (height + tileSize - 1) / tileSize;
  grid.tileReciprocal = TileGrid::reciprocalOf(tileSize);
  return grid;
}

// Every tile index is below kSeveralTiles.
static_assert(uint64_t(kMaxFramebufferSide / kMinTileSize) * (kMaxFramebufferSide / kMinTileSize) < kSeveralTiles);

namespace {

// Whether one edge leaves every pixel centre of [x0, x1] x [y0, y1] outside:
// the edge function is affine, so its largest value there is at the corner
// its steps point to.
bool edgeExcludes(const EdgeFunctions& e, int i, int x0, int x1, int y0, int y1) {
  const int64_t x = e.stepX[i] > 0 ? x1 : x0, y = e.stepY[i] > 0 ? y1 : y0;
  return e.stepX[i] * x + e.stepY[i] * y + e.offset[i] - e.bias[i] < 0;
}

}  // namespace

void binChunk(const TileGrid& grid, const std::vector<PackedTriangle>& triangles, bool byBounds, ChunkBins& bins) {
  const int tiles = grid.tileCount();
  const int size = grid.tileSize;
  bins.offsets.assign(size_t(tiles) + 1, 0);
  auto forEachTile = [&](const PackedTriangle& t, auto&& visit) {
    const int tx0 = grid.tileOf(t.minX), tx1 = grid.tileOf(t.maxX);
    const int ty0 = grid.tileOf(t.minY), ty1 = grid.tileOf(t.maxY);
    if (byBounds || (tx0 == tx1 && ty0 == ty1)) {
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) visit(ty * grid.tilesX + tx);
      return;
    }
    const EdgeFunctions e = edgeFunctions(t);
    for (int ty = ty0; ty <= ty1; ++ty) {
      const int y0 = std::max(int(t.minY), ty * size), y1 = std::min(int(t.maxY), ty * size + size - 1);
      for (int tx = tx0; tx <= tx1; ++tx) {
        const int x0 = std::max(int(t.minX), tx * size), x1 = std::min(int(t.maxX), tx * size + size - 1);
        if (edgeExcludes(e, 0, x0, x1, y0, y1) || edgeExcludes(e, 1, x0, x1, y0, y1) ||
            edgeExcludes(e, 2, x0, x1, y0, y1))
          continue;
        visit(ty * grid.tilesX + tx);
      }
    }
  };
  // Count, prefix-sum, then fill in triangle order: a stable counting sort.
  // The count notes each triangle's tiles, so that the fill need not read
  // the triangle again: the tile of one whose bounds lie in one tile (most
  // of a million small ones), or how many tiles it touches, listed in
  // severalTiles (a volume's long sides cross many tiles' bounds, and each
  // tile's edge tests were done twice).
  bins.tileOrCount.resize(triangles.size());
  bins.severalTiles.clear();
  for (uint32_t i = 0; i < triangles.size(); ++i) {
    const PackedTriangle& t = triangles[i];
    const int tx = grid.tileOf(t.minX), ty = grid.tileOf(t.minY);
    if (tx == grid.tileOf(t.maxX) && ty == grid.tileOf(t.maxY)) {
      const uint32_t tile = uint32_t(ty * grid.tilesX + tx);
      bins.tileOrCount[i] = tile;
      ++bins.offsets[size_t(tile) + 1];
      continue;
    }
    const size_t before = bins.severalTiles.size();
    forEachTile(t, [&](int several) {
      ++bins.offsets[size_t(several) + 1];
      bins.severalTiles.push_back(uint32_t(several));
    });
    bins.tileOrCount[i] = kSeveralTiles | uint32_t(bins.severalTiles.size() - before);
  }
  for (int i = 0; i < tiles; ++i) bins.offsets[size_t(i) + 1] += bins.offsets[size_t(i)];
  bins.entries.resize(bins.offsets.back());
  std::vector<uint32_t> cursor(bins.offsets.begin(), bins.offsets.end() - 1);
  const uint32_t* several = bins.severalTiles.data();
  for (uint32_t i = 0; i < triangles.size(); ++i) {
    const uint32_t tile = bins.tileOrCount[i];
    if (!(tile & kSeveralTiles)) {
      bins.entries[cursor[tile]++] = i;
      continue;
    }
    for (uint32_t k = 0; k < (tile & ~kSeveralTiles); ++k) bins.entries[cursor[*several++]++] = i;
  }
}

}  // namespace sl::raster
