#include "raster/rasterizer.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "raster/stage1_vertex.h"
#include "raster/stage2_clip.h"
#include "raster/stage3_setup.h"
#include "raster/stage4_bin.h"
#include "raster/stage5_coverage.h"
#include "raster/stage5_depth_only.h"
#include "raster/stage5_wrapping_stencil.h"
#include "raster/worker_pool.h"

namespace sl::raster {

RasterStats& RasterStats::operator+=(const RasterStats& o) {
  trianglesSubmitted += o.trianglesSubmitted;
  trianglesClippedAway += o.trianglesClippedAway;
  trianglesCulled += o.trianglesCulled;
  trianglesDegenerate += o.trianglesDegenerate;
  trianglesRasterized += o.trianglesRasterized;
  fragmentsCovered += o.fragmentsCovered;
  fragmentsPassed += o.fragmentsPassed;
  stencilWrites += o.stencilWrites;
  return *this;
}

namespace {

// Work is cut into pieces of fixed size; results never depend on the size.
constexpr uint32_t kVerticesPerTask = 4096;
constexpr uint32_t kTrianglesPerChunk = 4096;
// A cache line of depths, and of colors.
constexpr int kFloatsPerLine = 64 / sizeof(float);
constexpr int kColorsPerLine = 64 / sizeof(glm::vec4);
// How many chunks ahead a tile fetches its bin's bounds (renderTile).
constexpr size_t kBinPrefetchAhead = 16;
// A chunk's store of clipped vertices' varyings is indexed below kClippedVertex.
static_assert(uint64_t(kTrianglesPerChunk) * kMaxPolygonVertices * kMaxVaryings < kClippedVertex);
// One chunk of a draw's triangles through stages 2 to 4. A cache line of
// its own: two workers set up neighbouring chunks at once, and each writes
// its stats and its vectors' ends for every triangle (sharing lines took
// the spheres' 2-thread setup from 8.6 to 11.0 ms).
struct alignas(64) Chunk {
  uint32_t firstTriangle = 0, triangleCount = 0;
  std::vector<PackedTriangle> triangles;
  // triangles[i]'s varying setup, for a draw with varyings; else empty.
  std::vector<VaryingSetup> varyingSetups;
  // The varyings of the clipped polygons' vertices; the other triangles'
  // vertices keep theirs in DrawWork::shaded.
  std::vector<float> varyings;
  ChunkBins bins;
  RasterStats stats;
};

// Which of stage 5's loops a draw takes in a tile that is neither traced nor
// on the reference path: found once per draw (freezeDraws), not in every
// tile.
struct DrawPaths {
  bool depthOnly = false, wrappingStencil = false, visibleOnly = false;
  bool shades = false;       // a fragment or run shader
  bool writesDepth = false;  // depth test and depth writes on (GL 4.5 §17.3.6)
};

struct DrawWork {
  DrawCall call;
  DrawExecution exec;
  DrawPaths paths;
  ShadedVertices shaded;
  std::vector<uint32_t> outcodes;
  // Vertices inside every clip plane (outcode 0), divided, mapped to the
  // viewport and snapped once in stage 1; `windowFinite` as toWindow says.
  std::vector<SnappedVertex> snapped;
  std::vector<uint8_t> windowFinite;
  // For a draw with fewer indices than vertices, 1 for each vertex an index
  // names: only those are shaded (a shadow volume's side draw names 44 k of
  // the spheres' 521 k volume vertices). Empty for the others: all shaded.
  std::vector<uint8_t> referenced;
  uint32_t triangleCount = 0;
  std::vector<Chunk> chunks;  // the first chunkCount are this draw's
  size_t chunkCount = 0;
};

uint32_t vertexIndex(const DrawCall& call, size_t corner) {
  return call.indices.empty() ? uint32_t(corner) : call.indices[corner];
}

void countSetup(SetupResult result, RasterStats& stats) {
  switch (result) {
    case SetupResult::Emitted: ++stats.trianglesRasterized; break;
    case SetupResult::Culled: ++stats.trianglesCulled; break;
    case SetupResult::Degenerate: ++stats.trianglesDegenerate; break;
    case SetupResult::Empty: break;
  }
}

// Stages 2 and 3 for the triangles of one chunk, then stage 4 for the chunk.
void setupChunk(const DrawWork& work, const TileGrid& grid, bool binByBounds, Chunk& chunk) {
  const ClipContext& clip = work.exec.setup.clip;
  const size_t varyingCount = size_t(work.call.varyingCount);
  chunk.triangles.reserve(chunk.triangleCount);
  std::vector<VaryingSetup>* varyingSetups = varyingCount > 0 ? &chunk.varyingSetups : nullptr;
  if (varyingSetups) varyingSetups->reserve(chunk.triangleCount);
  ClippedPolygon polygon;
  const uint32_t vertexCount = work.shaded.size();
  for (uint32_t prim = chunk.firstTriangle; prim < chunk.firstTriangle + chunk.triangleCount; ++prim) {
    ++chunk.stats.trianglesSubmitted;
    const uint32_t i0 = vertexIndex(work.call, 3 * size_t(prim)), i1 = vertexIndex(work.call, 3 * size_t(prim) + 1),
                   i2 = vertexIndex(work.call, 3 * size_t(prim) + 2);
    if (i0 >= vertexCount || i1 >= vertexCount || i2 >= vertexCount) {
      ++chunk.stats.trianglesDegenerate;  // an index past the vertex count draws nothing
      continue;
    }
    const uint32_t codeA = work.outcodes[i0], codeB = work.outcodes[i1], codeC = work.outcodes[i2];
    ClipResult clipped = ClipResult::Inside;
    if (codeA | codeB | codeC) {  // clipping reads the vertices whole
      VertexOut a, b, c;
      work.shaded.load(i0, a);
      work.shaded.load(i1, b);
      work.shaded.load(i2, c);
      clipped = clipTriangle(clip, a, b, c, codeA, codeB, codeC, polygon);
    }
    if (clipped == ClipResult::Outside) {
      ++chunk.stats.trianglesClippedAway;
      continue;
    }
    if (clipped == ClipResult::Inside) {
      // Every corner has outcode 0: its window position is stage 1's.
      if (!(work.windowFinite[i0] & work.windowFinite[i1] & work.windowFinite[i2])) {
        ++chunk.stats.trianglesDegenerate;
        continue;
      }
      countSetup(setupTriangle(work.exec.setup, work.snapped[i0], work.snapped[i1], work.snapped[i2], {i0, i1, i2},
                               prim, chunk.triangles, varyingSetups),
                 chunk.stats);
      continue;
    }
    const int count = polygon.count;
    WindowVertex window[kMaxPolygonVertices];
    bool finite = true;
    for (int i = 0; i < count; ++i) finite &= toWindow(clip, polygon.vertices[size_t(i)], window[i]);
    if (!finite) {
      ++chunk.stats.trianglesDegenerate;
      continue;
    }
    // The polygon's vertices exist only here: the chunk keeps their varyings.
    SnappedVertex snapped[kMaxPolygonVertices];
    uint32_t source[kMaxPolygonVertices];
    for (int i = 0; i < count; ++i) {
      snapped[i] = snapToFixedPoint(window[i]);
      source[i] = kClippedVertex | uint32_t(chunk.varyings.size());
      const float* varyings = polygon.vertices[size_t(i)].varyings.data();
      chunk.varyings.insert(chunk.varyings.end(), varyings, varyings + varyingCount);
    }
    // A clipped polygon is convex: draw it as a fan, which keeps its facing.
    for (int i = 1; i + 1 < count; ++i) {
      countSetup(setupTriangle(work.exec.setup, snapped[0], snapped[i], snapped[i + 1],
                               {source[0], source[i], source[i + 1]}, prim, chunk.triangles, varyingSetups),
                 chunk.stats);
    }
  }
  binChunk(grid, chunk.triangles, binByBounds, chunk.bins);
}

// --debug-pixel: the pixel's buffers before and after each triangle.
struct PixelSnapshot {
  bool valid = false;
  float depth = 0.0f;
  int stencil = -1;
  glm::vec4 color{0.0f};
};

PixelSnapshot snapshot(const Framebuffer& fb, int x, int y) {
  PixelSnapshot s;
  if (x < 0 || y < 0 || x >= fb.width() || y >= fb.height()) return s;
  const size_t p = fb.pixelIndex(x, y);
  s.valid = true;
  if (fb.hasDepth()) s.depth = fb.depth()[p];
  if (fb.hasStencil()) s.stencil = fb.stencil()[p];
  if (fb.colorTargetCount() > 0) s.color = fb.color(0)[p];
  return s;
}

// One line for a triangle whose bounds hold the pixel: its edge functions
// there (exact, unbiased), whether the centre is covered under the top-left
// rule, and what the triangle changed.
void traceTriangle(const SetupTriangle& t, size_t draw, int x, int y, const PixelSnapshot& before,
                   const PixelSnapshot& after, std::vector<std::string>& log) {
  if (!before.valid || x < t.minX || x > t.maxX || y < t.minY || y > t.maxY) return;
  std::string line = "  draw " + std::to_string(draw) + " primitive " + std::to_string(t.primitiveId) +
                     (t.frontFacing ? " front" : " back") + " edges";
  bool covered = true;
  for (int i = 0; i < 3; ++i) {
    const int64_t e = t.stepX[i] * x + t.stepY[i] * y + t.offset[i];
    covered &= e - t.bias[i] >= 0;
    line += ' ';
    line += std::to_string(e);
    if (!t.bias[i]) line += "(top-left)";
  }
  line += covered ? " covered" : " not covered";
  if (covered) {
    line += "; depth " + std::to_string(before.depth) + " -> " + std::to_string(after.depth) + ", stencil " +
            std::to_string(before.stencil) + " -> " + std::to_string(after.stencil) + ", color " +
            std::to_string(before.color.r) + "," + std::to_string(before.color.g) + "," +
            std::to_string(before.color.b) + " -> " + std::to_string(after.color.r) + "," +
            std::to_string(after.color.g) + "," + std::to_string(after.color.b);
  }
  log.push_back(line);
}

}  // namespace

struct Rasterizer::Impl {
  explicit Impl(int threads) : pool(threads) {}
  WorkerPool pool;
  Framebuffer* target = nullptr;
  std::vector<DrawCall> queue;
  std::vector<DrawWork> work;  // reused by every finish()
  // queueClear()'s, done by the next finish() in each tile before its draws.
  std::optional<ClearValues> pendingClear;
};

Rasterizer::Rasterizer(const RasterConfig& config) : config_(config) {
  if (config.tileSize < kMinTileSize || config.tileSize > kMaxTileSize || config.tileSize % 8 != 0) {
    throw std::invalid_argument("tile size " + std::to_string(config.tileSize) +
                                " must be a multiple of 8 in [8, 512]");
  }
  if (config.threads < 0) throw std::invalid_argument("thread count must be >= 0");
  impl_ = std::make_unique<Impl>(config.threads);
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::draw(Framebuffer& target, DrawCall call) {
  if (impl_->target && impl_->target != &target) finish();
  if (call.varyingCount < 0 || call.varyingCount > kMaxVaryings) {
    throw std::invalid_argument("varying count " + std::to_string(call.varyingCount) + " outside [0, 16]");
  }
  if (!call.vertexShader) throw std::invalid_argument("draw call without a vertex shader");
  // Vertex indices share 32 bits with kClippedVertex (stage3_setup.h).
  if (call.vertexCount >= kClippedVertex) {
    throw std::invalid_argument("vertex count " + std::to_string(call.vertexCount) + " above 2^31 - 1");
  }
  if (call.runShader && call.fragmentShader) throw std::invalid_argument("draw call with two fragment shaders");
  if (call.runShader && call.shaderMayDiscard) throw std::invalid_argument("a run shader cannot discard");
  impl_->target = &target;
  impl_->queue.push_back(std::move(call));
}

namespace {

// Freezes the queued draws into work[0, drawCount) with their per-draw
// contexts. The work buffers are kept from one finish() to the next: reusing
// their memory avoids page faults that otherwise cost more than the
// rasterization itself.
void freezeDraws(std::vector<DrawCall>& queue, const Framebuffer& fb, std::vector<DrawWork>& work) {
  if (work.size() < queue.size()) work.resize(queue.size());
  for (size_t d = 0; d < queue.size(); ++d) {
    DrawWork& w = work[d];
    w.call = std::move(queue[d]);
    w.exec.call = &w.call;
    w.exec.setup = makeSetupContext(w.call.state, w.call.varyingCount, fb.width(), fb.height());
    const DepthState& depth = w.call.state.depth;
    w.paths = {drawsDepthOnly(w.call, fb), drawsWrappingStencil(w.call, fb), shadesVisibleOnly(w.call, fb),
               w.call.fragmentShader || w.call.runShader, depth.testEnabled && depth.writeMask};
    // Set for every draw: the work slot may hold an earlier draw's range.
    const DepthRange& range = w.call.state.depthRange;
    const bool clamp = w.exec.setup.clip.depthClamp;
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    w.exec.depthClampMin = clamp ? std::min(range.nearValue, range.farValue) : -kInfinity;
    w.exec.depthClampMax = clamp ? std::max(range.nearValue, range.farValue) : kInfinity;
    const size_t corners = w.call.indices.empty() ? w.call.vertexCount : w.call.indices.size();
    w.triangleCount = uint32_t(corners / 3);
    w.shaded.reset(w.call.vertexCount, w.exec.setup.clip.userPlanes != 0, w.call.varyingCount);
    w.outcodes.resize(w.call.vertexCount);
    w.snapped.resize(w.call.vertexCount);
    w.windowFinite.resize(w.call.vertexCount);
    w.referenced.clear();
    if (!w.call.indices.empty() && w.call.indices.size() < w.call.vertexCount) {
      w.referenced.assign(w.call.vertexCount, 0);
      for (const uint32_t index : w.call.indices)
        if (index < w.call.vertexCount) w.referenced[index] = 1;
    }
    w.chunkCount = (w.triangleCount + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
    if (w.chunks.size() < w.chunkCount) w.chunks.resize(w.chunkCount);
    for (size_t c = 0; c < w.chunkCount; ++c) {
      Chunk& chunk = w.chunks[c];
      chunk.firstTriangle = uint32_t(c) * kTrianglesPerChunk;
      chunk.triangleCount = std::min(kTrianglesPerChunk, w.triangleCount - chunk.firstTriangle);
      chunk.triangles.clear();
      chunk.varyingSetups.clear();
      chunk.varyings.clear();
      chunk.stats = {};
    }
  }
  queue.clear();
}

// A tile's counters, on a line of their own, as Chunk is: neighbouring
// tiles are drawn at once.
struct alignas(64) TileStats {
  RasterStats stats;
};

struct Task {
  size_t draw;
  uint32_t index;
};

// Stage 1: vertices, in parallel over fixed ranges of every draw.
void shadeAllVertices(WorkerPool& pool, std::span<DrawWork> draws) {
  std::vector<Task> tasks;
  for (size_t d = 0; d < draws.size(); ++d)
    for (uint32_t first = 0; first < draws[d].call.vertexCount; first += kVerticesPerTask) tasks.push_back({d, first});
  pool.parallelFor(tasks.size(), [&](size_t t) {
    DrawWork& w = draws[tasks[t].draw];
    const uint32_t begin = tasks[t].index, end = std::min(begin + kVerticesPerTask, w.call.vertexCount);
    // Shaded a block at a time into VertexOuts that stay in L1, then
    // classified, divided and snapped across the block, and stored: the
    // shader's stores are done before the loops that read them back.
    std::array<VertexOut, kWindowBlockSize> block;
    std::array<uint32_t, kWindowBlockSize> ids;
    WindowBlock window;
    const bool all = w.referenced.empty();
    for (uint32_t first = begin; first < end; first += kWindowBlockSize) {
      // The block's vertices, less those that no index names.
      const uint32_t blockEnd = std::min(first + kWindowBlockSize, end);
      uint32_t count = 0;
      for (uint32_t i = first; i < blockEnd; ++i) {
        ids[count] = i;
        count += all || w.referenced[i];
      }
      shadeVertices(w.call, ids.data(), std::span(block.data(), count));
      toWindowBlock(w.exec.setup.clip, block.data(), int(count), window);
      for (uint32_t k = 0; k < count; ++k) {
        const uint32_t i = ids[k];
        w.outcodes[i] = window.outcode[k];
        w.windowFinite[i] = window.finite[k];
        if (window.finite[k])
          w.snapped[i] = {int64_t(window.subpixelX[k]), int64_t(window.subpixelY[k]), window.depth[k], window.invW[k]};
        w.shaded.store(i, block[k]);
      }
    }
  });
}

// Stages 2 to 4: clip, set up and bin, in parallel over chunks.
void setupAllChunks(WorkerPool& pool, std::span<DrawWork> draws, const TileGrid& grid, bool binByBounds) {
  std::vector<Task> tasks;
  for (size_t d = 0; d < draws.size(); ++d)
    for (uint32_t c = 0; c < draws[d].chunkCount; ++c) tasks.push_back({d, c});
  pool.parallelFor(tasks.size(), [&](size_t t) {
    DrawWork& w = draws[tasks[t].draw];
    setupChunk(w, grid, binByBounds, w.chunks[tasks[t].index]);
  });
}

// Triangle `index` of a chunk, set up for drawing.
SetupTriangle unpackTriangle(const Chunk& chunk, uint32_t index) {
  return unpack(chunk.triangles[index], chunk.varyingSetups.empty() ? nullptr : &chunk.varyingSetups[index]);
}

// Where the triangle's vertices keep their varyings (kClippedVertex); none
// for a draw without varyings.
TriangleVaryings varyingsOf(const DrawWork& work, const Chunk& chunk, const SetupTriangle& t) {
  TriangleVaryings varyings{};
  if (work.call.varyingCount == 0) return varyings;
  for (int i = 0; i < 3; ++i) {
    const uint32_t source = t.varyingSource[i];
    varyings.vertex[i] = source & kClippedVertex ? chunk.varyings.data() + (source & ~kClippedVertex)
                                                 : work.shaded.varyings(source);
  }
  return varyings;
}

// TileVisibility's buffers, which each worker keeps from one tile to the
// next: allocating and zeroing them per tile showed in the camera passes'
// profiles.
struct VisibilityScratch {
  struct Recorded {
    const DrawWork* work;
    const Chunk* chunk;
    uint32_t index;  // in the chunk's triangles
  };
  std::vector<Recorded> triangles;  // tested since the last shade, in order
  std::vector<int32_t> winners;     // the tile's pixels row by row; kNone where no fragment passed
  std::vector<uint32_t> start, next;
  std::vector<int32_t> x, y;
};

// Visible-only shading's record of a tile (stage5_coverage.h): the triangles
// tested so far, and per pixel the one whose fragment passed last.
class TileVisibility {
 public:
  TileVisibility(const TileRect& rect, VisibilityScratch& scratch)
      : rect_(rect), width_(rect.x1 - rect.x0), scratch_(scratch) {
    triangles_.clear();  // (left by a tile whose draw threw)
  }

  // Tests the triangles of a tile's bin of one chunk and records them.
  void testBin(const DrawWork& work, const Chunk& chunk, std::span<const uint32_t> entries, Framebuffer& fb,
               RasterStats& stats) {
    std::vector<int32_t>& winners = scratch_.winners;
    if (!recording_) winners.assign(size_t(width_) * size_t(rect_.y1 - rect_.y0), kNone);
    recording_ = true;
    const VisibilityRecord record{winners.data(), int32_t(triangles_.size())};
    testVisibilityBin(work.exec, chunk.triangles, entries, rect_, fb, stats, record);
    for (const uint32_t index : entries) triangles_.push_back({&work, &chunk, index});
  }

  // Shades each recorded triangle's pixels, in the order the triangles came
  // and each one's pixels row by row (a run shader's gathered into runs,
  // shaded when a run is full, another draw's triangle comes, or at the
  // end); then forgets them. The pixels are distinct, so the order of their
  // writes does not matter.
  void shade(Framebuffer& fb) {
    if (triangles_.empty()) return;
    // The colors are written below: their lines fetched while the pixels
    // are sorted (rows a framebuffer's width apart, as the depths').
    for (int target = 0; target < fb.colorTargetCount(); ++target) {
      const glm::vec4* color = fb.color(target).data();
      for (int row = rect_.y0; row < rect_.y1; ++row)
        for (int column = rect_.x0; column < rect_.x1; column += kColorsPerLine)
          __builtin_prefetch(color + fb.pixelIndex(column, row), 1);
    }
    // Counting sort of the pixels by winner.
    const std::vector<int32_t>& winners = scratch_.winners;
    std::vector<uint32_t>& start = scratch_.start;
    std::vector<uint32_t>& next = scratch_.next;
    std::vector<int32_t>& x = scratch_.x;
    std::vector<int32_t>& y = scratch_.y;
    start.assign(triangles_.size() + 1, 0);
    for (const int32_t w : winners)
      if (w != kNone) ++start[size_t(w) + 1];
    for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    if (x.size() < start.back()) {
      x.resize(start.back());
      y.resize(start.back());
    }
    next.assign(start.begin(), start.end() - 1);
    for (int row = rect_.y0, p = 0; row < rect_.y1; ++row) {
      for (int column = rect_.x0; column < rect_.x1; ++column, ++p) {
        const int32_t w = winners[size_t(p)];
        if (w == kNone) continue;
        const uint32_t k = next[size_t(w)]++;
        x[k] = column;
        y[k] = row;
      }
    }
    for (size_t i = 0; i < triangles_.size(); ++i) {
      const int count = int(start[i + 1] - start[i]);
      if (count == 0) continue;
      const Recorded& r = triangles_[i];
      const SetupTriangle t = unpackTriangle(*r.chunk, r.index);
      const TriangleVaryings varyings = varyingsOf(*r.work, *r.chunk, t);
      if (r.work->call.runShader) {
        runs_.add(r.work->exec, t, varyings, x.data() + start[i], y.data() + start[i], count, fb);
      } else {
        shadeVisible(r.work->exec, t, varyings, x.data() + start[i], y.data() + start[i], count, fb);
      }
    }
    runs_.flush(fb);
    triangles_.clear();
    recording_ = false;
  }

 private:
  static constexpr int32_t kNone = -1;
  using Recorded = VisibilityScratch::Recorded;
  TileRect rect_;
  int width_;
  VisibilityScratch& scratch_;
  bool recording_ = false;  // the winners hold this tile's, since the last shade
  std::vector<Recorded>& triangles_ = scratch_.triangles;
  VisibleRuns runs_;
};

// Stages 5 and 6 for one tile: a queued clear first, then it walks draws,
// chunks and bins in submission order. Tiles are disjoint, so workers never
// touch the same pixel; only the tile that holds the debug pixel writes to
// debugLog.
void renderTile(int tile, const ClearValues* clear, std::span<const DrawWork> draws,
                std::span<const uint32_t* const> binOffsets, const TileGrid& grid, Framebuffer& fb,
                const RasterConfig& config, uint64_t batch, RasterStats& stats, std::vector<std::string>& debugLog) {
  const int tx = tile % grid.tilesX, ty = tile / grid.tilesX;
  const TileRect rect{tx * grid.tileSize, ty * grid.tileSize, std::min((tx + 1) * grid.tileSize, fb.width()),
                      std::min((ty + 1) * grid.tileSize, fb.height())};
  const int px = config.debugPixelX, py = config.debugPixelY;
  const bool traced = px >= rect.x0 && px < rect.x1 && py >= rect.y0 && py < rect.y1;
  if (traced) {
    debugLog.push_back("batch " + std::to_string(batch) + ": pixel (" + std::to_string(px) + ", " +
                        std::to_string(py) + ") in tile " + std::to_string(tile) + " of a " +
                        std::to_string(fb.width()) + "x" + std::to_string(fb.height()) + " framebuffer");
  }
  // The traced tile and the reference path shade every fragment as it
  // passes, so that the trace shows each triangle's color.
  thread_local VisibilityScratch visibilityScratch;
  TileVisibility visibility(rect, visibilityScratch);
  TileDepthBounds depthBounds;
  TileStencilSums stencilSums(rect);
  const bool fastPaths = !traced && !config.referencePath;
  // A queued clear, done while the tile's lines are in cache for its draws:
  // one pass over the framebuffer's memory instead of two.
  if (clear) clearPixels(fb, *clear, rect.x0, rect.y0, rect.x1, rect.y1);
  const bool depthCleared = clear && clear->clearDepth && clear->depthWriteMask;
  // The tile's stored depths, fetched before its draws test them: its rows
  // lie a framebuffer's width apart, which the hardware prefetcher does not
  // follow, and the depth loops waited on their first loads of each row.
  if (fb.hasDepth() && !depthCleared) {
    const float* depth = fb.depth().data();
    for (int y = rect.y0; y < rect.y1; ++y)
      for (int x = rect.x0; x < rect.x1; x += kFloatsPerLine) __builtin_prefetch(depth + fb.pixelIndex(x, y), 1);
  }
  size_t bin = 0;  // the chunk's place in binOffsets
  for (size_t d = 0; d < draws.size(); ++d) {
    const DrawWork& w = draws[d];
    if (w.paths.writesDepth) depthBounds.forget();
    const bool visibleOnly = fastPaths && w.paths.visibleOnly;
    // A draw that may write color in another way comes after the colors of
    // the triangles recorded before it.
    if (!visibleOnly && w.paths.shades) visibility.shade(fb);
    const bool depthOnly = fastPaths && w.paths.depthOnly;
    const bool wrappingStencil = fastPaths && w.paths.wrappingStencil;
    if (!wrappingStencil) stencilSums.apply(fb);
    for (size_t c = 0; c < w.chunkCount; ++c, ++bin) {
      // A tile's bins are scattered through memory, one per chunk of every
      // draw: fetch the bounds of a later one while this one is drawn.
      if (bin + kBinPrefetchAhead < binOffsets.size()) __builtin_prefetch(binOffsets[bin + kBinPrefetchAhead] + tile);
      const Chunk& chunk = w.chunks[c];
      const uint32_t end = chunk.bins.offsets[size_t(tile) + 1];
      const std::span<const uint32_t> bin(chunk.bins.entries.data() + chunk.bins.offsets[size_t(tile)],
                                          chunk.bins.entries.data() + end);
      // Most of a tile's bins are empty where a scene has many small draws
      // (the box field's 146 draws per tile).
      if (bin.empty()) continue;
      if (depthOnly) {
        rasterizeDepthOnlyBin(w.exec, chunk.triangles, bin, rect, fb, stats);
        continue;
      }
      if (wrappingStencil) {
        rasterizeWrappingStencilBin(w.exec, chunk.triangles, bin, rect, &depthBounds, stencilSums, fb, stats);
        continue;
      }
      if (visibleOnly) {
        visibility.testBin(w, chunk, bin, fb, stats);
        continue;
      }
      for (uint32_t e = chunk.bins.offsets[size_t(tile)]; e < end; ++e) {
        // The triangles of a tile are scattered through the chunk: fetch the
        // next ones while this one is drawn (measured: README, Performance).
        if (e + kPrefetchAhead < end) {
          const uint32_t next = chunk.bins.entries[e + kPrefetchAhead];
          __builtin_prefetch(&chunk.triangles[next]);  // one cache line
          if (!chunk.varyingSetups.empty()) __builtin_prefetch(&chunk.varyingSetups[next]);
        }
        const uint32_t index = chunk.bins.entries[e];
        const SetupTriangle t = unpackTriangle(chunk, index);
        const TriangleVaryings varyings = varyingsOf(w, chunk, t);
        const PixelSnapshot before = traced ? snapshot(fb, px, py) : PixelSnapshot{};
        if (config.referencePath) {
          rasterizeTriangleReference(w.exec, t, varyings, rect, fb, stats);
        } else {
          rasterizeTriangle(w.exec, t, varyings, rect, fb, stats, nullptr, &depthBounds);
        }
        if (traced) traceTriangle(t, d, px, py, before, snapshot(fb, px, py), debugLog);
      }
    }
  }
  stencilSums.apply(fb);
  visibility.shade(fb);
}

}  // namespace

void Rasterizer::finish() {
  if (impl_->queue.empty() && !impl_->pendingClear) return;
  Framebuffer& fb = *impl_->target;
  const std::optional<ClearValues> clear = impl_->pendingClear;
  impl_->pendingClear.reset();
  if (impl_->queue.empty()) {  // a clear alone: no batch, nothing traced
    impl_->target = nullptr;
    impl_->pool.parallelFor(size_t(fb.height()),
                            [&](size_t y) { clearPixels(fb, *clear, 0, int(y), fb.width(), int(y) + 1); });
    return;
  }
  const TileGrid grid = makeTileGrid(fb.width(), fb.height(), config_.tileSize);
  const size_t drawCount = impl_->queue.size();
  freezeDraws(impl_->queue, fb, impl_->work);
  impl_->target = nullptr;
  const std::span<DrawWork> draws(impl_->work.data(), drawCount);

  WorkerPool& pool = impl_->pool;
  shadeAllVertices(pool, draws);
  // The reference path and the debug trace see every triangle of the bounds.
  setupAllChunks(pool, draws, grid, config_.referencePath || config_.debugPixelX >= 0);
  // After binning, which sizes the offset arrays.
  std::vector<const uint32_t*> binOffsets;
  for (const DrawWork& w : draws)
    for (size_t c = 0; c < w.chunkCount; ++c) binOffsets.push_back(w.chunks[c].bins.offsets.data());
  std::vector<TileStats> tileStats(size_t(grid.tileCount()));
  pool.parallelFor(size_t(grid.tileCount()), [&](size_t tile) {
    renderTile(int(tile), clear ? &*clear : nullptr, draws, binOffsets, grid, fb, config_, batch_,
               tileStats[tile].stats, debugLog_);
  });
  // Counters summed in a fixed order; then release the draws' shaders (and
  // what they captured).
  for (const DrawWork& w : draws)
    for (size_t c = 0; c < w.chunkCount; ++c) stats_ += w.chunks[c].stats;
  for (const TileStats& s : tileStats) stats_ += s.stats;
  for (DrawWork& w : draws) w.call = DrawCall{};
  ++batch_;
}

void Rasterizer::parallelFor(int count, const std::function<void(int)>& body) {
  if (count > 0) impl_->pool.parallelFor(size_t(count), [&](size_t i) { body(int(i)); });
}

void Rasterizer::queueClear(Framebuffer& target, const ClearValues& values) {
  finish();
  impl_->target = &target;
  impl_->pendingClear = values;
}

void Rasterizer::clear(Framebuffer& target, const ClearValues& values) {
  queueClear(target, values);
  finish();
}

}  // namespace sl::raster
