// The device: a tile-based, multithreaded rasterizer with OpenGL 4.5
// semantics for clipping, rasterization and per-fragment operations.
//
// Draws are queued with their complete state and executed by finish():
//   stage1_vertex      shade every vertex once (parallel over vertex ranges)
//   stage2_clip        assemble triangles, clip in homogeneous space against
//                      near/far (unless depth clamp), user clip distances and
//                      the x/y guard band; perspective divide, viewport
//   stage3_setup       snap to fixed point, cull by facing, edge functions
//                      with the top-left rule, depth plane, polygon offset
//   stage4_bin         sort triangles into screen tiles, in submission order
//   stage5_coverage    per tile: which pixel centres each triangle covers
//   stage6_fragment    per fragment: shader, stencil test, depth test, stencil
//                      update, depth write, blend, color mask
// A tile is owned by one worker at a time and processes its triangles in
// submission order, so the output is bit-identical for every thread count and
// every tile size.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/conventions.h"
#include "raster/framebuffer.h"
#include "raster/render_state.h"

namespace sl::raster {

// What a vertex shader writes: gl_Position, gl_ClipDistance[] and varyings.
struct VertexOut {
  glm::vec4 clip{0.0f, 0.0f, 0.0f, 1.0f};
  std::array<float, kMaxClipPlanes> clipDistance{};
  std::array<float, kMaxVaryings> varyings{};
};

// Called once for each vertex index in [0, vertexCount). Must be a pure
// function of its index (it runs on several threads, in any order).
using VertexShader = std::function<void(uint32_t vertexIndex, VertexOut& out)>;

// What a fragment shader reads.
struct FragmentIn {
  int x = 0, y = 0;          // pixel column and row (row 0 = top)
  float depth = 0.0f;        // window depth, after polygon offset and clamp
  bool frontFacing = true;   // gl_FrontFacing
  uint32_t primitiveId = 0;  // gl_PrimitiveID: triangle index within the draw
  const float* varyings = nullptr;  // perspective-correct, varyingCount floats
};

// What a fragment shader writes: one RGBA value per color target.
struct FragmentOut {
  std::array<glm::vec4, kMaxColorTargets> color{};
};

// Returns false to discard the fragment (GLSL `discard`). Must be a pure
// function of its input; runs on several threads.
using FragmentShader = std::function<bool(const FragmentIn& in, FragmentOut& out)>;

// A run of fragments of one draw in one tile, each one's FragmentIn, for a
// shader that shades many at once. Structure of arrays, so that the shader's
// loops over the run vectorise: varying k of fragment i is varying(k)[i].
// The fragments are distinct pixels, of one triangle or of several (visible-
// only shading gathers the few pixels each of many small triangles won into
// one run); each triangle's come row by row, columns increasing. A run holds
// at most kMaxTileSize of them.
struct FragmentRun {
  int count = 0;
  const int* x = nullptr;        // count columns
  const int* y = nullptr;        // count rows
  const float* depth = nullptr;  // count window depths
  const bool* frontFacings = nullptr;      // count facings
  const uint32_t* primitiveIds = nullptr;  // count primitive indices
  const float* varyings = nullptr;
  int stride = 0;  // floats from one varying's row to the next's
  const float* varying(int k) const { return varyings + size_t(k) * size_t(stride); }
};

// color[target][i]: what fragment i of the run writes to color target
// `target`, zeroed before the shader runs; null for the targets the
// framebuffer does not have.
struct FragmentRunOut {
  std::array<glm::vec4*, kMaxColorTargets> color{};
};

// A fragment shader that shades a run at a time; it cannot discard. Must
// give each fragment what it would give that fragment alone (a run of one),
// and be a pure function of its input; runs on several threads.
using RunShader = std::function<void(const FragmentRun& in, FragmentRunOut& out)>;

struct DrawCall {
  RenderState state;
  uint32_t vertexCount = 0;
  // Triangle list (GL_TRIANGLES). Empty: vertices 0, 1, 2, 3, ... in order.
  // The indices must stay alive until Rasterizer::finish() returns.
  std::span<const uint32_t> indices;
  VertexShader vertexShader;
  int varyingCount = 0;
  // Empty: no color is written (a depth/stencil-only pass).
  FragmentShader fragmentShader;
  // Instead of fragmentShader (never both): the shader over runs. What
  // passes the early tests is shaded in runs; the reference path shades
  // runs of one.
  RunShader runShader;
  // When the shader can discard, depth and stencil are tested after it runs
  // (late tests); otherwise before it, which gives the same result faster.
  bool shaderMayDiscard = false;
};

struct RasterConfig {
  int threads = 0;                    // 0: one per hardware thread
  int tileSize = kDefaultTileSize;    // multiple of 8 in [8, 512]
  // Use the per-pixel reference rasterization instead of the fast path
  // (same bytes, slower; for tests and for debugging the fast path).
  bool referencePath = false;
  // Trace one pixel (column, row from the top) through every triangle that
  // may touch it: its edge functions, coverage, and the stencil, depth and
  // color before and after. Read the trace with debugLog(). -1: off.
  int debugPixelX = -1, debugPixelY = -1;
};

// Counters summed over tiles in a fixed order (deterministic).
struct RasterStats {
  uint64_t trianglesSubmitted = 0;
  uint64_t trianglesClippedAway = 0;  // entirely outside the clip volume
  uint64_t trianglesCulled = 0;       // removed by face culling
  uint64_t trianglesDegenerate = 0;   // zero area after snapping, or NaN
  uint64_t trianglesRasterized = 0;   // after clipping (a clipped one may add)
  uint64_t fragmentsCovered = 0;      // pixel centres covered
  uint64_t fragmentsPassed = 0;       // passed stencil and depth tests
  uint64_t stencilWrites = 0;         // fragments that changed a stencil value
  RasterStats& operator+=(const RasterStats& o);
};

class Rasterizer {
 public:
  explicit Rasterizer(const RasterConfig& config = {});
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  // Queues a draw into `target`. A draw into another framebuffer than the
  // queued ones first finishes those.
  void draw(Framebuffer& target, DrawCall call);
  // Executes every queued draw, then clears the queue.
  void finish();
  // Finishes queued draws, then clears the framebuffer (in parallel).
  void clear(Framebuffer& target, const ClearValues& values);
  // Finishes queued draws, then queues a clear of `target` before the draws
  // queued after it. Like a draw it is done by finish(): each tile is cleared
  // as it is drawn, while its lines are in cache, where clear() writes the
  // whole framebuffer and the draws then read it back from memory.
  void queueClear(Framebuffer& target, const ClearValues& values);

  // Runs body(i) for i in [0, count) on this rasterizer's workers: for the
  // per-pixel CPU passes of techniques, so that they honour the thread
  // count. body must only write data owned by index i (deterministic).
  void parallelFor(int count, const std::function<void(int)>& body);

  const RasterConfig& config() const { return config_; }
  // Totals since construction or the last resetStats().
  const RasterStats& stats() const { return stats_; }
  // The trace of RasterConfig's debug pixel, one line per event, in the
  // order the pixel saw them (deterministic: one tile holds the pixel).
  const std::vector<std::string>& debugLog() const { return debugLog_; }
  void resetStats() { stats_ = {}; }

 private:
  struct Impl;
  RasterConfig config_;
  RasterStats stats_;
  std::vector<std::string> debugLog_;
  uint64_t batch_ = 0;  // finish() calls that drew something, for the trace
  std::unique_ptr<Impl> impl_;
};

}  // namespace sl::raster
