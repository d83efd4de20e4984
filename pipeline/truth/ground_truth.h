// The ground truth: Embree 3 rays from the very surface points the
// rasterizer's G-buffer saw, so that the truth and a technique speak about
// the same point at every pixel.
//
// From each covered pixel's world position and face normal (pipeline/frame.h)
// it answers: is each light visible (hard shadows; self-intersection avoided
// by skipping the pixel's own triangle in an intersection filter, not by an
// epsilon); how many triangles facing and facing away from the light the
// segment to one chosen light crosses (what a correct stencil holds for
// z-pass, z-fail and the open-mesh counting method); what fraction of an
// area light is visible (stratified samples, fixed seed); where the mirror
// ray first hits; how occluded the hemisphere is. It also casts the primary
// rays through the pixel centres and marks pixels where Embree sees another
// surface than the rasterizer did (excluded from statistics).
//
// Decisions a report relies on (details in embree_scene.h):
// - Visibility is occlusion only: a spot light's cone and any light's range
//   do not make a point unlit here (the shading applies them, passes.h).
// - Points whose normal faces away from a light are traced like any other;
//   the segment then usually meets their own mesh. What such a pixel means
//   (attached shadow) is the report's decision.
// - Shadow rays start at the G-buffer position itself (tnear 0) and skip the
//   pixel's own triangle by its (meshId, primitiveId), and triangles exactly
//   coplanar with it; every other triangle blocks, either face, blended ones
//   too; alpha-masked texels below the cutoff let light through.
// - A frame meshId >= scene.meshes.size() (the planar-shadow technique's own
//   floor) is not in the truth scene: such pixels are marked primaryMismatch
//   and traced with nothing skipped.
// - Area lights: visibility is the sample fraction; blockerMesh, blocker
//   distance and the crossings still describe the ray to the light's centre.
// - Crossings keep every triangle Embree reports once (a triangle reported
//   twice through two BVH leaves counts once); a ray exactly through an edge
//   or vertex shared by several triangles counts each of them, where a
//   stencil rasterizer's fill rule would count one. Counts do not depend on
//   traversal order.
// - The output is the same for every thread count (rows in parallel, each
//   pixel's random numbers from its own seeded stream, sampling.h).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/frame.h"
#include "pipeline/scene.h"

namespace sl::truth {

struct TruthOptions {
  // Area lights: a point or spot light becomes a sphere of this radius, a
  // directional light a cone of this angular radius (radians). 0: hard.
  float lightRadius = 0.0f;
  int areaSamples = 16;       // stratified samples per pixel and area light
  uint32_t seed = 1;          // for every random choice: same seed, same bytes
  bool crossings = true;      // count shadow-volume crossings for crossingsLight
  int crossingsLight = 0;     // the light whose crossings are counted (none if out of range)
  bool reflections = false;   // trace the mirror ray of every covered mirror pixel
  // The mirrors (mesh ids; empty: every covered pixel is a mirror), how many
  // mirrors deep a mirror ray goes (a mirror hit with bounces left shows
  // the next bounce under its own shading), and the opacity of a mirror's
  // own shading over what it reflects, as the reflection techniques draw it
  // (techniques/reflections/mirrors.h).
  std::vector<int32_t> mirrorMeshes;
  int reflectionBounces = 1;
  float mirrorOpacity = 0.0f;
  int aoSamples = 0;          // ambient-occlusion rays per pixel, 0 = off
  float aoDistance = 1.0f;    // world units
  int threads = 0;            // 0: one per core (raster::WorkerPool)
};

// Sets `options` to trace the reflections a reflection technique drew in
// `frame`: its mirrors, as many bounces as it followed, its mirror opacity;
// reflections off for a frame without any (Frame::reflection empty).
void traceReflectionsOf(const Frame& frame, TruthOptions& options);

// Per-pixel truth, row 0 at the top, same size as the frame it was made for.
struct TruthFrame {
  int width = 0, height = 0, lightCount = 0;
  // visibility[p * lightCount + l]: 1 lit, 0 shadowed, a fraction for area
  // lights; 1 for background pixels.
  std::vector<float> visibility;
  // The first occluder between the point and each light: mesh id and
  // triangle, -1 when lit. Lets a report tell self-shadowing (acne: the
  // occluder is the receiver's own mesh) from other shadow.
  std::vector<int32_t> blockerMesh, blockerPrimitive;  // [p * lightCount + l]
  // Distance from the point to that occluder (world units), 0 when lit.
  std::vector<float> blockerDistance;                  // [p * lightCount + l]
  // Crossings of the segment point -> crossingsLight (to infinity for a
  // directional light): triangles whose front faces the light, triangles
  // whose back faces it. The pixel's own triangle is not counted.
  std::vector<uint16_t> crossingsLightFacing, crossingsAwayFacing;
  int crossingsLight = -1;  // the light they were counted for, -1 for none
  // 1 where Embree's primary ray through the pixel centre hits another
  // triangle than the rasterizer recorded (or hits where it drew nothing, or
  // misses where it drew), and where the frame's meshId is not in the scene.
  // Camera rays see what the G-buffer draws: blended materials left out,
  // single-sided back faces culled, alpha masks applied.
  std::vector<uint8_t> primaryMismatch;
  // Mirror ray's first hit (camera-ray rules): world position, w = mesh id,
  // or w = -1 for none. Empty unless options.reflections.
  std::vector<glm::vec4> reflectionHit;
  // What the mirror ray sees, shaded by the G-buffer's shading function
  // (base color and texture times pipeline/passes.h lambertIrradiance with
  // these hard shadows; the sky color where it escapes), rgb, w = 1 on
  // mirror pixels. The reflection techniques' Frame::reflection is judged
  // against it. Empty unless options.reflections.
  std::vector<glm::vec4> reflectionColor;
  // Fraction of cosine-weighted hemisphere rays (around the normal facing
  // the camera) unoccluded within aoDistance; 1 for background. Empty unless
  // options.aoSamples > 0.
  std::vector<float> ambientAccess;
  uint64_t raysCast = 0;  // every Embree query, primary rays included

  // Every pixel lit, no occluder, no crossing (counted for light 0), no
  // mismatch: what compute() starts from (reflections and ambient access
  // stay empty).
  static TruthFrame allLit(int width, int height, int lightCount);
};

// The scene as Embree sees it: the same world-space float positions the
// rasterizer draws. Built once, then queried for any number of frames.
class GroundTruth {
 public:
  // The scene must outlive the GroundTruth (reflections shade its materials).
  explicit GroundTruth(const Scene& scene);
  ~GroundTruth();
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  // The truth for the surface points of `frame`, seen from `camera` with an
  // image of frame.width x frame.height, lit by `lights`. Throws InputError
  // for a frame without G-buffer planes or options out of range. Thread-safe
  // (const): several computes may run at once.
  TruthFrame compute(const Frame& frame, const Camera& camera, std::span<const Light> lights,
                     const TruthOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sl::truth
