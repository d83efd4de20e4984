#include "techniques/reflections/environment_probe.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "pipeline/errors.h"
#include "techniques/reflections/cube_map.h"

namespace sl {

std::vector<TechniqueParameter> environmentProbeParameters() {
  std::vector<TechniqueParameter> all = mirrorParameters();
  all.push_back({"shadows", "shadow-map", "technique name",
                 "the shadow technique of the scene and of the cube map's six faces"});
  all.push_back({"probe", "", "x,y,z world units",
                 "where the cube map is rendered from; default the centre of the mirrors' bounding box, moved "
                 "off a planar mirror's plane along its normal (towards the camera) to 1% of the scene's diagonal"});
  all.push_back({"size", "256", "texels", "cube map face size, a power of two from 1 to 2048"});
  all.push_back({"min_lod", "0", "mip levels",
                 "finest mip level sampled (GL_TEXTURE_MIN_LOD): 0 sharp, each level doubles the blur"});
  all.push_back({"normal", "shading", "shading | face",
                 "the normal a ray is reflected about: interpolated vertex normals, or the triangle's face normal "
                 "(what the ground truth's mirror rays use)"});
  return all;
}

std::vector<float> numberListParameter(const ParameterSet& parameters, std::string_view name, size_t count,
                                       std::string_view technique) {
  const std::string text = parameters.text(name);
  const auto refuse = [&]() {
    return InputError(std::string(technique) + ": " + std::string(name) + " must be " + std::to_string(count) +
                      " numbers separated by commas, not '" + text + "'");
  };
  std::vector<float> numbers;
  const char* at = text.data();
  const char* end = text.data() + text.size();
  while (true) {
    float value = 0.0f;
    const auto [next, error] = std::from_chars(at, end, value);
    if (error != std::errc() || !std::isfinite(value)) throw refuse();
    numbers.push_back(value);
    if (next == end) break;
    if (*next != ',') throw refuse();
    at = next + 1;
  }
  if (numbers.size() != count) throw refuse();
  return numbers;
}

namespace {

// The default probe: the centre of the mirrors' bounds (of the scene's when
// there is no mirror), pushed off every planar mirror whose plane passes
// closer than `clearance` to it, on the side facing the eye.
glm::vec3 defaultProbe(const Scene& scene, const std::vector<Mirror>& mirrors, const glm::vec3& eyeWorld,
                       float clearance) {
  if (mirrors.empty()) return 0.5f * (scene.boundsMin + scene.boundsMax);
  glm::vec3 low(std::numeric_limits<float>::infinity()), high(-std::numeric_limits<float>::infinity());
  for (const Mirror& mirror : mirrors) {
    low = glm::min(low, scene.meshes[size_t(mirror.meshId)].boundsMin);
    high = glm::max(high, scene.meshes[size_t(mirror.meshId)].boundsMax);
  }
  glm::vec3 probe = 0.5f * (low + high);
  for (const Mirror& mirror : mirrors) {
    if (mirror.plane == glm::vec4(0.0f)) continue;  // curved
    const glm::vec4 plane = planeFacing(mirror.plane, eyeWorld);
    const float distance = glm::dot(plane, glm::vec4(probe, 1.0f));
    if (std::abs(distance) < clearance) probe += (clearance - distance) * glm::vec3(plane);
  }
  return probe;
}

int faceSizeParameter(const ParameterSet& parameters, std::string_view technique) {
  const float size = parameters.number("size");
  const int whole = int(size);
  if (size != float(whole) || whole < 1 || whole > 2048 || (whole & (whole - 1)) != 0) {
    throw InputError(std::string(technique) + ": size must be a power of two from 1 to 2048, not " +
                     parameters.text("size"));
  }
  return whole;
}

}  // namespace

EnvironmentProbe environmentProbeFrom(const Scene& scene, const glm::vec3& eyeWorld, const ParameterSet& parameters,
                                     std::string_view technique) {
  EnvironmentProbe probe;
  probe.mirrors = findMirrors(scene, parameters.text("mirror"), false, technique);
  probe.opacity = mirrorOpacityParameter(parameters, technique);
  probe.shadows = &shadowTechniqueParameter(parameters, technique);
  probe.size = faceSizeParameter(parameters, technique);
  probe.minLod = parameters.number("min_lod");
  if (probe.minLod < 0.0f) {
    throw InputError(std::string(technique) + ": min_lod must not be negative, not " + parameters.text("min_lod"));
  }
  const std::string normal = parameters.text("normal");
  if (normal != "shading" && normal != "face") {
    throw InputError(std::string(technique) + ": normal must be shading or face, not '" + normal + "'");
  }
  probe.shadingNormal = normal == "shading";
  const float diagonal = std::max(glm::length(scene.boundsMax - scene.boundsMin), 1e-3f);
  probe.nearPlane = 1e-3f * diagonal;
  if (!parameters.text("probe").empty()) {
    const std::vector<float> xyz = numberListParameter(parameters, "probe", 3, technique);
    probe.probeWorld = {xyz[0], xyz[1], xyz[2]};
  } else {
    probe.probeWorld = defaultProbe(scene, probe.mirrors, eyeWorld, 0.01f * diagonal);
  }
  return probe;
}

glm::vec3 shadingNormalAt(const MeshInstance& mesh, int triangle, const glm::vec3& pWorld) {
  const size_t first = 3 * size_t(triangle);
  const uint32_t ia = mesh.indices[first], ib = mesh.indices[first + 1], ic = mesh.indices[first + 2];
  const glm::vec3 a = mesh.positions[ia], b = mesh.positions[ib], c = mesh.positions[ic];
  // Barycentric weights by the sub-triangles' areas along the face normal.
  const glm::vec3 faceNormal = glm::cross(b - a, c - a);
  const float area = glm::dot(faceNormal, faceNormal);
  if (!(area > 0.0f)) return glm::vec3(0.0f);
  const float wb = glm::dot(glm::cross(pWorld - a, c - a), faceNormal) / area;
  const float wc = glm::dot(glm::cross(b - a, pWorld - a), faceNormal) / area;
  const float wa = 1.0f - wb - wc;
  const glm::vec3 n = wa * mesh.normals[ia] + wb * mesh.normals[ib] + wc * mesh.normals[ic];
  const float length = glm::length(n);
  return length > 0.0f ? n / length : glm::normalize(faceNormal);
}

namespace {

bool isMirrorMesh(const std::vector<Mirror>& mirrors, int32_t meshId) {
  return std::any_of(mirrors.begin(), mirrors.end(), [&](const Mirror& m) { return m.meshId == meshId; });
}

// The normal a mirror pixel reflects about, on the camera's side.
glm::vec3 mirrorNormal(const Scene& scene, const Frame& frame, size_t p, bool shadingNormal) {
  const glm::vec3 faceNormal = glm::normalize(glm::vec3(frame.normal[p]));
  if (!shadingNormal || frame.primitiveId[p] < 0) return faceNormal;
  const glm::vec3 n = shadingNormalAt(scene.meshes[size_t(frame.meshId[p])], frame.primitiveId[p],
                                      glm::vec3(frame.position[p]));
  if (n == glm::vec3(0.0f)) return faceNormal;
  return glm::dot(n, faceNormal) < 0.0f ? -n : n;
}

// The angle between two unit directions, accurate for small angles.
float angleBetween(const glm::vec3& a, const glm::vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Step 3: each mirror pixel's sample direction, zero elsewhere. mirrorOf
// holds the mirror mesh per pixel, -1 for none.
std::vector<glm::vec3> sampleDirections(raster::Rasterizer& rasterizer, const FrameRequest& request,
                                        const EnvironmentProbe& probe, const EnvironmentLookup& lookup,
                                        const Frame& frame, const std::vector<int32_t>& mirrorOf) {
  const int width = frame.width;
  std::vector<glm::vec3> sampleDirection(mirrorOf.size(), glm::vec3(0.0f));
  rasterizer.parallelFor(frame.height, [&](int y) {
    for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
      if (mirrorOf[p] < 0) continue;
      const glm::vec3 pWorld(frame.position[p]);
      const glm::vec3 view = glm::normalize(pWorld - request.camera.eye);
      const glm::vec3 n = mirrorNormal(*request.scene, frame, p, probe.shadingNormal);
      const glm::vec3 reflected = glm::normalize(view - 2.0f * glm::dot(view, n) * n);
      sampleDirection[p] = glm::normalize(lookup(pWorld, reflected));
    }
  });
  return sampleDirection;
}

// Steps 4 and 5: the footprint against the neighbours on the same mirror,
// the trilinear sample at max(min_lod, footprint lod).
void sampleReflections(raster::Rasterizer& rasterizer, const CubeMap& cube, float minLod,
                       const std::vector<glm::vec3>& sampleDirection, const std::vector<int32_t>& mirrorOf,
                       Frame& frame) {
  const int width = frame.width, height = frame.height;
  const size_t pixels = mirrorOf.size(), none = pixels;
  const auto neighbour = [&](size_t p, size_t forward, size_t backward) -> const glm::vec3* {
    if (forward < pixels && mirrorOf[forward] == mirrorOf[p]) return &sampleDirection[forward];
    if (backward < pixels && mirrorOf[backward] == mirrorOf[p]) return &sampleDirection[backward];
    return nullptr;
  };
  rasterizer.parallelFor(height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const size_t p = size_t(y) * size_t(width) + size_t(x);
      if (mirrorOf[p] < 0) continue;
      const glm::vec3* right = neighbour(p, x + 1 < width ? p + 1 : none, x > 0 ? p - 1 : none);
      const glm::vec3* below =
          neighbour(p, y + 1 < height ? p + size_t(width) : none, y > 0 ? p - size_t(width) : none);
      float angle = 0.0f;
      if (right) angle = std::max(angle, angleBetween(sampleDirection[p], *right));
      if (below) angle = std::max(angle, angleBetween(sampleDirection[p], *below));
      const float lod = cube.footprintLod(sampleDirection[p], angle);
      frame.reflection[p] = glm::vec4(cube.sampleLod(sampleDirection[p], lod, minLod), 1.0f);
    }
  });
}

}  // namespace

void renderEnvironmentReflection(RenderContext& context, const FrameRequest& request, const EnvironmentProbe& probe,
                                 const EnvironmentLookup& lookup, Frame& frame) {
  // Step 2 first: the frame is copied out of the framebuffers, which the
  // cube map's renders then reuse.
  probe.shadows->render(context, request, probe.shadows->parse(), frame);
  const size_t pixels = size_t(frame.width) * size_t(frame.height);

  // The mirror pixels, then what they reflect (step 1 only when one is seen).
  std::vector<int32_t> mirrorOf(pixels, -1);
  bool anyMirror = false;
  for (size_t p = 0; p < pixels; ++p) {
    if (frame.position[p].w > 0.0f && isMirrorMesh(probe.mirrors, frame.meshId[p])) {
      mirrorOf[p] = frame.meshId[p];
      anyMirror = true;
    }
  }
  frame.reflection.assign(pixels, glm::vec4(0.0f));
  if (anyMirror) {
    const std::vector<glm::vec3> sampleDirection =
        sampleDirections(context.rasterizer, request, probe, lookup, frame, mirrorOf);
    const CubeMap cube = renderCubeMap(context, request, *probe.shadows, probe.shadows->parse(), probe.probeWorld,
                                       probe.size, probe.nearPlane);
    sampleReflections(context.rasterizer, cube, probe.minLod, sampleDirection, mirrorOf, frame);
  }

  frame.mirrorMeshes.clear();
  for (const Mirror& mirror : probe.mirrors) frame.mirrorMeshes.push_back(mirror.meshId);
  frame.reflectionDepth = 1;
  frame.mirrorOpacity = probe.opacity;
  composeMirrorPixels(context.rasterizer, probe.opacity, frame);
}

void EnvironmentProbeTechnique::prepareScene(Scene& scene, const ParameterSet& parameters) const {
  const Technique& shadows = shadowTechniqueParameter(parameters, name());
  addMirrorFloor(scene, parameters, name());
  shadows.prepareScene(scene, shadows.parse());
}

void EnvironmentProbeTechnique::render(RenderContext& context, const FrameRequest& request,
                                       const ParameterSet& parameters, Frame& frame) const {
  const EnvironmentProbe probe = environmentProbeFrom(*request.scene, request.camera.eye, parameters, name());
  renderEnvironmentReflection(context, request, probe, lookupFor(request, parameters, probe), frame);
}

}  // namespace sl
