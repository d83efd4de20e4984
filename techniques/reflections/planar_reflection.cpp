#include "techniques/reflections/planar_reflection.h"

#include <algorithm>
#include <array>

#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/light_depth_map.h"
#include "techniques/reflections/mirrors.h"
#include "techniques/unshadowed.h"

namespace sl {

using raster::CompareFunc;
using raster::StencilOp;

std::vector<TechniqueParameter> PlanarReflectionTechnique::parameters() const {
  std::vector<TechniqueParameter> all = mirrorParameters();
  all.push_back({"method", "geometry", "geometry | camera",
                 "reflect the scene by the mirror's matrix, or reflect the camera and clip at the mirror"});
  all.push_back({"depth", "1", "mirror bounces",
                 "how many mirrors deep reflections go (a mirror seen in a mirror); 1 to 4"});
  all.push_back({"shadows", "shadow-map", "technique name",
                 "the shadow technique of the scene and of its reflection (method=geometry: unshadowed, "
                 "shadow-map or raytraced-shadow)"});
  return all;
}

void PlanarReflectionTechnique::prepareScene(Scene& scene, const ParameterSet& parameters) const {
  const Technique& shadows = shadowTechniqueParameter(parameters, name());
  addMirrorFloor(scene, parameters, name());
  shadows.prepareScene(scene, shadows.parse());
}

namespace {

enum class Method { Geometry, Camera };

// Nested stencil values: level L (0 = the camera's view) owns `bits` bits
// of the stencil, from bit L * bits up. A pixel's value at level L names
// the mirror (1-based) visible there, 0 for none.
struct StencilLevels {
  int bits = 8;
  int maxMirrors() const { return (1 << bits) - 1; }
  uint8_t levelMask(int level) const { return uint8_t(((1 << bits) - 1) << (level * bits)); }
  // The bits of levels 0 .. level, the pixels a level-(level + 1) pass selects.
  uint8_t maskThrough(int level) const {
    uint8_t mask = 0;
    for (int l = 0; l <= level; ++l) mask |= levelMask(l);
    return mask;
  }
  uint8_t value(int level, size_t mirrorIndex) const { return uint8_t((mirrorIndex + 1) << (level * bits)); }
  // The mirror index at `level` of a stencil value, -1 for none.
  int mirrorAt(uint8_t stencil, int level) const { return int((stencil & levelMask(level)) >> (level * bits)) - 1; }
};

struct Settings {
  Method method = Method::Geometry;
  int depth = 1;
  float opacity = 0.2f;
  std::vector<Mirror> mirrors;
  const Technique* shadows = nullptr;
  StencilLevels stencil;
};

Settings settingsFrom(const Scene& scene, const ParameterSet& parameters, std::string_view technique) {
  Settings s;
  const std::string method = parameters.text("method");
  if (method == "geometry") {
    s.method = Method::Geometry;
  } else if (method == "camera") {
    s.method = Method::Camera;
  } else {
    throw InputError(std::string(technique) + ": method must be geometry or camera, not '" + method + "'");
  }
  const float depth = parameters.number("depth");
  if (depth != float(int(depth)) || depth < 1.0f || depth > 4.0f) {
    throw InputError(std::string(technique) + ": depth must be a whole number from 1 to 4, not " +
                     parameters.text("depth"));
  }
  s.depth = int(depth);
  s.opacity = mirrorOpacityParameter(parameters, technique);
  s.mirrors = findMirrors(scene, parameters.text("mirror"), true, technique);
  s.shadows = &shadowTechniqueParameter(parameters, technique);
  const std::string shadows(s.shadows->name());
  if (s.method == Method::Geometry && shadows != "unshadowed" && shadows != "shadow-map" &&
      shadows != "raytraced-shadow") {
    throw InputError(std::string(technique) +
                     ": method=geometry takes its shadows from unshadowed, shadow-map or raytraced-shadow; "
                     "use method=camera for '" + shadows + "'");
  }
  // Geometry nests every level in one stencil; the camera method nests one
  // level per reflected view, each with a stencil of its own.
  s.stencil.bits = s.method == Method::Geometry ? 8 / s.depth : 8;
  if (int(s.mirrors.size()) > s.stencil.maxMirrors()) {
    throw InputError(std::string(technique) + ": " + std::to_string(s.mirrors.size()) + " mirrors are more than " +
                     std::to_string(s.stencil.maxMirrors()) + " (the stencil holds " +
                     std::to_string(s.stencil.bits) + " bits per level at depth " + std::to_string(s.depth) + ")");
  }
  return s;
}

// Index of the mirror with this mesh id, -1 for none.
int mirrorIndexOf(const std::vector<Mirror>& mirrors, int32_t meshId) {
  for (size_t i = 0; i < mirrors.size(); ++i)
    if (mirrors[i].meshId == meshId) return int(i);
  return -1;
}

// Marks the stencil bits of `level` with the mirror each pixel shows: every
// item writes its own value on depth pass (REPLACE; 0 for what is not a
// mirror), within the pixels selected by `select` in the levels above.
StateAdjuster markMirrors(const Settings& s, int level, uint8_t select, int skipMirror) {
  return [&s, level, select, skipMirror](const DrawItem& item, raster::RenderState& state) {
    const int mirror = mirrorIndexOf(s.mirrors, item.meshId);
    raster::StencilFace face;
    face.func = level == 0 ? CompareFunc::Always : CompareFunc::Equal;
    face.readMask = level == 0 ? 0 : s.stencil.maskThrough(level - 1);
    face.ref = uint8_t(select | (mirror >= 0 && mirror != skipMirror ? s.stencil.value(level, size_t(mirror)) : 0));
    face.writeMask = s.stencil.levelMask(level);
    face.depthPass = StencilOp::Replace;
    state.stencil.enabled = true;
    state.stencil.front = face;
    state.stencil.back = face;
  };
}

// The shadows of the reflected surfaces (method=geometry): visibility for
// the points of a G-buffer frame.
class ReflectedShadows {
 public:
  ReflectedShadows(RenderContext& context, const FrameRequest& request, std::span<const DrawItem> items,
                   const Technique& shadows)
      : name_(shadows.name()), request_(request) {
    if (name_ == "shadow-map") {
      // The shadow-map technique's light depth maps and biases, with its
      // default parameters, fitted to the whole scene (the reflection sees
      // more than the camera's frustum).
      const ParameterSet defaults = shadows.parse();
      const int size = mapSizeParameter(defaults, name_);
      const DepthBias bias = depthBiasFrom(defaults);
      maps_.resize(request.lights.size());
      for (size_t l = 0; l < request.lights.size(); ++l) {
        tests_.push_back(lightDepthMapTest(context, items, *request.scene, request.lights[l], size, bias, false,
                                           compareNearest, maps_[l]));
      }
    } else if (name_ == "raytraced-shadow") {
      truth_ = std::make_unique<truth::GroundTruth>(*request.scene);
    }
  }

  void apply(raster::Rasterizer& rasterizer, Frame& frame) const {
    const size_t lightCount = request_.lights.size();
    if (truth_) {
      truth::TruthOptions options;
      options.crossings = false;
      options.threads = rasterizer.config().threads;
      frame.visibility = truth_->compute(frame, request_.camera, request_.lights, options).visibility;
      return;
    }
    if (tests_.empty()) return;  // unshadowed
    const int width = frame.width;
    rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        for (size_t l = 0; l < lightCount; ++l) {
          frame.visibility[p * lightCount + l] =
              tests_[l](glm::vec3(frame.position[p]), glm::vec3(frame.normal[p])).visibility;
        }
      }
    });
  }

 private:
  std::string_view name_;
  const FrameRequest& request_;
  std::vector<LightDepthMap> maps_;
  std::vector<ReceiverTest> tests_;
  std::unique_ptr<truth::GroundTruth> truth_;
};

// One reflected view of method=geometry: the mirrors it went through, as
// the product of their reflections, and its stencil value.
struct ReflectionPath {
  glm::mat4 worldFromReflected{1.0f};  // M = R_1 R_2 ... R_L: the scene drawn as M p
  glm::vec3 eye{0.0f};                 // M^-1 applied to the camera's eye
  int lastMirror = -1;
  glm::vec4 clipPlane{0.0f};  // the last mirror's plane, facing the eye that looks into it
  uint8_t stencil = 0;
};

// Reflection colors of method=geometry for every level-0 mirror pixel.
void reflectByGeometry(RenderContext& context, const FrameRequest& request, const Settings& s,
                       std::span<const DrawItem> items, const std::vector<uint8_t>& mainStencil,
                       std::vector<glm::vec4>& reflection) {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  const size_t pixels = mainStencil.size();
  const ReflectedShadows shadows(context, request, items, *s.shadows);

  // Level by level: each reflected view's G-buffer, then its shading.
  std::vector<ReflectionPath> paths{{glm::mat4(1.0f), request.camera.eye, -1, glm::vec4(0.0f), 0}};
  std::vector<uint8_t> stencil = mainStencil;
  std::vector<std::vector<glm::vec4>*> levelColor;  // [level - 1]: each level's shaded view
  for (int level = 1; level <= s.depth; ++level) {
    // The views of this level: every path of the last one, through every
    // mirror it sees (a planar mirror cannot see itself).
    std::array<uint32_t, 256> count{};
    for (const uint8_t value : stencil) ++count[value & s.stencil.maskThrough(level - 1)];
    std::vector<ReflectionPath> next;
    for (const ReflectionPath& path : paths) {
      for (size_t k = 0; k < s.mirrors.size(); ++k) {
        const uint8_t value = uint8_t(path.stencil | s.stencil.value(level - 1, k));
        if (int(k) == path.lastMirror || count[value] == 0) continue;
        const glm::vec4 plane = planeFacing(s.mirrors[k].plane, path.eye);
        ReflectionPath reflected;
        reflected.worldFromReflected = path.worldFromReflected * reflectionMatrix(plane);
        reflected.eye = reflectPoint(plane, path.eye);
        reflected.lastMirror = int(k);
        reflected.clipPlane = plane;
        reflected.stencil = value;
        next.push_back(reflected);
      }
    }
    if (next.empty()) break;
    paths = std::move(next);

    raster::Framebuffer& gbuffer =
        context.framebuffers.get("reflection-" + std::to_string(level), gbufferDesc(request.width, request.height));
    rasterizer.clear(gbuffer, {});
    std::copy(stencil.begin(), stencil.end(), gbuffer.stencil().begin());
    const bool marksNext = level < s.depth;
    const bool odd = level % 2 == 1;  // an odd number of reflections flips the winding
    for (const ReflectionPath& path : paths) {
      const StateAdjuster mark =
          marksNext ? markMirrors(s, level, path.stencil, path.lastMirror) : StateAdjuster{};
      drawSurfaces(rasterizer, gbuffer, items, clipFromWorld * path.worldFromReflected, path.eye,
                   [&](const DrawItem& item, raster::RenderState& state) {
                     if (mark) {
                       mark(item, state);
                     } else {
                       raster::StencilFace face;
                       face.func = CompareFunc::Equal;
                       face.ref = path.stencil;
                       face.readMask = s.stencil.maskThrough(level - 1);
                       state.stencil = {true, face, face};
                     }
                     if (odd) state.cull.frontFace = raster::FrontFace::Clockwise;
                     // The mirror itself lies in the clip plane: it must not
                     // cover its own reflection.
                     if (item.meshId == s.mirrors[size_t(path.lastMirror)].meshId) {
                       state.stencil.front.func = state.stencil.back.func = CompareFunc::Never;
                       state.stencil.front.writeMask = state.stencil.back.writeMask = 0;
                     }
                   },
                   // What lies behind the mirror is cut away: the scene
                   // is clipped before the reflection moves it.
                   path.clipPlane);
    }
    rasterizer.finish();
    stencil.assign(gbuffer.stencil().begin(), gbuffer.stencil().end());

    Frame& view = context.scratch<Frame>("planar-reflection-level-" + std::to_string(level));
    frameFromGBuffer(rasterizer, gbuffer, int(request.lights.size()), view);
    shadows.apply(rasterizer, view);
    shadeLambert(rasterizer, gbuffer, request.lights, view);
    levelColor.push_back(&view.color);
  }

  // From the deepest level up: a mirror seen at one level shows the next
  // level's reflection with its own shading over it (step 3).
  const int levels = int(levelColor.size());
  for (int level = levels - 1; level >= 1; --level) {
    std::vector<glm::vec4>& upper = *levelColor[size_t(level - 1)];
    const std::vector<glm::vec4>& deeper = *levelColor[size_t(level)];
    for (size_t p = 0; p < pixels; ++p) {
      if (s.stencil.mirrorAt(stencil[p], level) < 0) continue;
      upper[p] = glm::vec4((1.0f - s.opacity) * glm::vec3(deeper[p]) + s.opacity * glm::vec3(upper[p]), 1.0f);
    }
  }
  for (size_t p = 0; p < pixels; ++p) {
    if (s.stencil.mirrorAt(mainStencil[p], 0) >= 0 && levels > 0)
      reflection[p] = glm::vec4(glm::vec3((*levelColor[0])[p]), 1.0f);
  }
}

// Reflection colors of method=camera for every level-0 mirror pixel: per
// mirror, the reflected camera's frame, read mirrored left to right.
void reflectByCamera(RenderContext& context, const FrameRequest& request, const Settings& s,
                     const ParameterSet& parameters, const Technique& self, const std::vector<uint8_t>& mainStencil,
                     std::vector<glm::vec4>& reflection) {
  const Technique& viewTechnique = s.depth > 1 ? self : *s.shadows;
  const ParameterSet viewParameters =
      s.depth > 1 ? self.parse({"method=camera", "depth=" + std::to_string(s.depth - 1),
                                "shadows=" + std::string(s.shadows->name()), "mirror=" + parameters.text("mirror"),
                                "mirror_opacity=" + parameters.text("mirror_opacity")})
                  : s.shadows->parse();
  std::array<uint32_t, 256> count{};
  for (const uint8_t value : mainStencil) ++count[value];
  const int width = request.width;
  Frame& view = context.scratch<Frame>("planar-reflection-view-" + std::to_string(s.depth));
  for (size_t k = 0; k < s.mirrors.size(); ++k) {
    const uint8_t value = s.stencil.value(0, k);
    if (count[value] == 0) continue;
    const glm::vec4 plane = planeFacing(s.mirrors[k].plane, request.camera.eye);
    FrameRequest reflected = request;
    reflected.camera = reflectCamera(request.camera, plane);
    reflected.clipPlane = plane;  // keeps the mirror's front: what the eye sees in it
    reflected.recordShadowCasters = false;
    reflected.recordStencilFill = false;
    viewTechnique.render(context, reflected, viewParameters, view);
    context.rasterizer.parallelFor(request.height, [&](int y) {
      const size_t row = size_t(y) * size_t(width);
      for (int x = 0; x < width; ++x) {
        if (mainStencil[row + size_t(x)] != value) continue;
        reflection[row + size_t(x)] = glm::vec4(glm::vec3(view.color[row + size_t(width - 1 - x)]), 1.0f);
      }
    });
  }
}

}  // namespace

void PlanarReflectionTechnique::render(RenderContext& context, const FrameRequest& request,
                                       const ParameterSet& parameters, Frame& frame) const {
  const Settings s = settingsFrom(*request.scene, parameters, name());
  const std::vector<DrawItem> items = makeDrawList(*request.scene);

  // Step 1: the mirrors into the stencil, where each is the visible surface.
  raster::Framebuffer& marks = context.framebuffers.get("reflection-0", gbufferDesc(request.width, request.height));
  drawGBuffer(context.rasterizer, marks, items, cameraClipFromWorld(request), request.camera.eye,
              markMirrors(s, 0, 0, -1), request.clipPlane);
  const std::vector<uint8_t> mainStencil(marks.stencil().begin(), marks.stencil().end());

  // Step 2: what every mirror pixel reflects.
  const size_t pixels = size_t(request.width) * size_t(request.height);
  std::vector<glm::vec4>& reflection =
      context.scratch<Frame>("planar-reflection-result-" + std::to_string(s.depth)).reflection;
  reflection.assign(pixels, glm::vec4(0.0f));
  if (s.method == Method::Geometry) {
    reflectByGeometry(context, request, s, items, mainStencil, reflection);
  } else {
    reflectByCamera(context, request, s, parameters, *this, mainStencil, reflection);
  }

  // Step 4, the scene as normal: last here, since the reflection passes
  // reuse the camera's framebuffers (and diff reads its G-buffer). Then
  // step 3 over the mirror pixels.
  s.shadows->render(context, request, s.shadows->parse(), frame);
  std::swap(frame.reflection, reflection);  // both keep their memory for the next frame
  frame.mirrorMeshes.clear();
  for (const Mirror& mirror : s.mirrors) frame.mirrorMeshes.push_back(mirror.meshId);
  frame.reflectionDepth = s.depth;
  frame.mirrorOpacity = s.opacity;
  composeMirrorPixels(context.rasterizer, s.opacity, frame);
}

}  // namespace sl
