// Stage 4: binning. Each set-up triangle is listed in every screen tile its
// pixel bounds overlap, less the tiles one of its edges excludes whole: the
// long slivers of shadow volumes and the large triangles of walls have
// bounds full of tiles they never touch, and each would cost the tile loop
// a pass over its bands to find that out (hierarchical rejection, as in
// Greene 96, "Hierarchical Polygon Tiling with Coverage Masks"). Triangles
// are set up in fixed-size chunks (in parallel); each chunk sorts its own
// triangles into tiles with a stable counting sort, so a tile that walks the
// chunks in order sees its triangles in submission order, however the chunks
// were scheduled.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/stage3_setup.h"

namespace sl::raster {

struct TileGrid {
  int tileSize = kDefaultTileSize;
  int tilesX = 0, tilesY = 0;
  int width = 0, height = 0;
  // floor(2^32 / tileSize) + 1: for a pixel coordinate p in [0, 2^23),
  // (p * tileReciprocal) >> 32 is p / tileSize exactly (the error term,
  // below p / 2^32, stays under 1 / tileSize for tiles up to 512), without
  // the integer division that was a third of binning's time.
  uint64_t tileReciprocal = reciprocalOf(kDefaultTileSize);
  static constexpr uint64_t reciprocalOf(int size) { return (uint64_t(1) << 32) / uint64_t(size) + 1; }
  int tileCount() const { return tilesX * tilesY; }
  int tileOf(int pixel) const { return int((uint64_t(uint32_t(pixel)) * tileReciprocal) >> 32); }
};

TileGrid makeTileGrid(int width, int height, int tileSize);

// One chunk's triangles by tile: the triangles of tile t are
// entries[offsets[t] .. offsets[t + 1]), indices into the chunk, ascending.
struct ChunkBins {
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> entries;
  // Binning's own: each triangle's tile if its bounds lie in one, else
  // kSeveralTiles | how many tiles it touches, listed in severalTiles.
  std::vector<uint32_t> tileOrCount;
  std::vector<uint32_t> severalTiles;
};

// Set in ChunkBins::tileOrCount for a triangle whose bounds span tiles (tile
// indices stay below it: kMaxFramebufferSide).
inline constexpr uint32_t kSeveralTiles = 0x80000000u;

// byBounds: every tile of the bounds, none rejected (the reference path, and
// the debug pixel's trace of every triangle whose bounds hold the pixel).
void binChunk(const TileGrid& grid, const std::vector<PackedTriangle>& triangles, bool byBounds, ChunkBins& bins);

}  // namespace sl::raster
