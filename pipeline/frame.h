// A rendered frame: what a technique hands back to the command line, and
// what the ground truth and the diff reports read.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

namespace sl {

struct Frame {
  int width = 0, height = 0;
  int lightCount = 0;
  // Final color, linear RGBA, row 0 at the top.
  std::vector<glm::vec4> color;
  // Camera depth buffer (window depth in [0, 1], 1 where nothing was drawn).
  std::vector<float> depth;
  // The raw stencil of the technique's stencil pass for the request's
  // stencilLight (zeros if none).
  std::vector<uint8_t> stencil;
  // Fill: fragments the stencil passes covered per pixel, summed over every
  // light (the lecture's overdraw), when the request asked for it and the
  // technique draws stencil passes; empty otherwise.
  std::vector<uint32_t> stencilFill;
  // Light visibility per pixel and light, pixel-major: visibility[p * lightCount + l];
  // 1 lit, 0 shadowed, fractions for filtering techniques.
  std::vector<float> visibility;
  // The visible surface per pixel in world space: xyz and w = 1 where a
  // surface was drawn, w = 0 for background.
  std::vector<glm::vec4> position;
  // Geometric (face) normal of the visible surface, facing the camera; w = 1 covered.
  std::vector<glm::vec4> normal;
  // What the technique found between each pixel and each light, when it
  // knows (a shadow map can store its casters' mesh ids): caster mesh id at
  // [p * lightCount + l], -1 for none. Empty when the technique does not say.
  // The diff report uses it to tell self-shadowing acne from other false shadow.
  std::vector<int32_t> shadowCaster;
  // What each mirror pixel reflects, for the reflection techniques: linear
  // RGB of the reflected surface (or the sky) as the mirror sees it, w = 1 on
  // mirror pixels and 0 elsewhere. The final color blends it with the
  // mirror's own shading; the diff judges this plane against the truth's
  // mirror rays. Empty for techniques without reflections.
  std::vector<glm::vec4> reflection;
  // The reflection techniques' mirrors (mesh ids), how many mirror-in-mirror
  // bounces they followed, and the opacity of a mirror's own shading over
  // its reflection: what the truth needs to trace the same reflections.
  std::vector<int32_t> mirrorMeshes;
  int reflectionDepth = 0;
  float mirrorOpacity = 0.0f;
  // Which instance and triangle is visible, -1 for background (for the ground truth).
  std::vector<int32_t> meshId;
  std::vector<int32_t> primitiveId;
};

}  // namespace sl
