#include "raster/stage4_bin.h"

namespace sl::raster {

TileGrid makeTileGrid(int width, int height, int tileSize) {
  TileGrid grid;
  grid.tileSize = tileSize;
  grid.width = width;
  grid.height = height;
  grid.tilesX = (width + tileSize - 1) / tileSize;
  grid.tilesY = (height + tileSize - 1) / tileSize;
  return grid;
}

void binChunk(const TileGrid& grid, const std::vector<PackedTriangle>& triangles, ChunkBins& bins) {
  const int tiles = grid.tileCount();
  bins.offsets.assign(size_t(tiles) + 1, 0);
  auto forEachTile = [&](const PackedTriangle& t, auto&& visit) {
    const int tx0 = t.minX / grid.tileSize, tx1 = t.maxX / grid.tileSize;
    const int ty0 = t.minY / grid.tileSize, ty1 = t.maxY / grid.tileSize;
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) visit(ty * grid.tilesX + tx);
  };
  // Count, prefix-sum, then fill in triangle order: a stable counting sort.
  for (const PackedTriangle& t : triangles) forEachTile(t, [&](int tile) { ++bins.offsets[size_t(tile) + 1]; });
  for (int i = 0; i < tiles; ++i) bins.offsets[size_t(i) + 1] += bins.offsets[size_t(i)];
  bins.entries.resize(bins.offsets.back());
  std::vector<uint32_t> cursor(bins.offsets.begin(), bins.offsets.end() - 1);
  for (uint32_t i = 0; i < triangles.size(); ++i) {
    forEachTile(triangles[i], [&](int tile) { bins.entries[cursor[size_t(tile)]++] = i; });
  }
}

}  // namespace sl::raster
