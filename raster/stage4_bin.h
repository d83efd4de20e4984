// Stage 4: binning. Each set-up triangle is listed in every screen tile its
// pixel bounds overlap. Triangles are set up in fixed-size chunks (in
// parallel); each chunk sorts its own triangles into tiles with a stable
// counting sort, so a tile that walks the chunks in order sees its triangles
// in submission order, however the chunks were scheduled.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/stage3_setup.h"

namespace sl::raster {

struct TileGrid {
  int tileSize = kDefaultTileSize;
  int tilesX = 0, tilesY = 0;
  int width = 0, height = 0;
  int tileCount() const { return tilesX * tilesY; }
};

TileGrid makeTileGrid(int width, int height, int tileSize);

// One chunk's triangles by tile: the triangles of tile t are
// entries[offsets[t] .. offsets[t + 1]), indices into the chunk, ascending.
struct ChunkBins {
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> entries;
};

void binChunk(const TileGrid& grid, const std::vector<PackedTriangle>& triangles, ChunkBins& bins);

}  // namespace sl::raster
