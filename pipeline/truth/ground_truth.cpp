// The ground truth per pixel: primary cross-check, light visibility and
// occluders, crossings, area lights, mirror rays and ambient occlusion, all
// from the G-buffer's surface point (ground_truth.h, embree_scene.h).
//
// Rows are traced in parallel on a WorkerPool of options.threads;
// each pixel writes only its own outputs and draws its random numbers from
// its own stream (sampling.h), so the bytes do not depend on the thread
// count. Ray counts are summed per row, then over rows in order.
#include "pipeline/truth/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "pipeline/truth/embree_scene.h"
#include "pipeline/truth/sampling.h"
#include "raster/worker_pool.h"

namespace sl::truth {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// A ray from a surface point towards a light: direction (unnormalised for
// point and spot lights: the light is at t = 1) and the end of the segment.
struct LightRay {
  glm::vec3 dir{0.0f};
  float tfar = 0.0f;
  float worldPerT = 1.0f;  // world units per unit of t
  bool valid = false;      // false when the point is at the light itself
};

LightRay rayToPoint(const glm::vec3& pWorld, const glm::vec3& target) {
  LightRay ray;
  ray.dir = target - pWorld;
  ray.tfar = 1.0f;
  ray.worldPerT = glm::length(ray.dir);
  ray.valid = ray.worldPerT > 0.0f;
  return ray;
}

LightRay rayToDirection(const glm::vec3& towardsLight) {
  LightRay ray;
  ray.dir = glm::normalize(towardsLight);
  ray.tfar = kInfinity;
  ray.valid = true;
  return ray;
}

// The ray to the light's centre (the hard-shadow ray).
LightRay centreRay(const Light& light, const glm::vec3& pWorld) {
  if (light.type == Light::Type::Directional) return rayToDirection(-light.direction);
  return rayToPoint(pWorld, light.position);
}

// Sample `square` of an area light: for point and spot lights a disk of the
// given radius through the light's centre, facing the point; for a
// directional light a cone of that angular radius around its direction.
LightRay areaSampleRay(const Light& light, const glm::vec3& pWorld, float radius, glm::vec2 square) {
  if (light.type == Light::Type::Directional) {
    const float angle = std::min(radius, glm::half_pi<float>());
    return rayToDirection(sampleCone(glm::normalize(-light.direction), angle, square));
  }
  const glm::vec3 towards = light.position - pWorld;
  if (glm::length(towards) == 0.0f) return rayToPoint(pWorld, light.position);
  glm::vec3 t, b;
  basisAround(glm::normalize(towards), t, b);
  const glm::vec2 d = concentricDisk(square);
  return rayToPoint(pWorld, light.position + radius * (d.x * t + d.y * b));
}

// The camera ray through pixel (x, y)'s centre, in world space: its
// direction has view-space z = -1, so the near and far planes are at
// t = near and t = far, as the rasterizer clips (pipeline/scene.h).
struct CameraRays {
  glm::mat3 worldFromView;
  float tanHalfFov, aspect;
  int width, height;

  CameraRays(const Camera& camera, int w, int h)
      : worldFromView(glm::inverse(glm::mat3(camera.viewFromWorld()))),
        tanHalfFov(std::tan(0.5f * glm::radians(camera.fovYDegrees))),
        aspect(float(w) / float(h)),
        width(w),
        height(h) {}

  glm::vec3 dir(int x, int y) const {
    // Pixel centre to normalised device coordinates; row 0 is the top.
    const float ndcX = 2.0f * (float(x) + 0.5f) / float(width) - 1.0f;
    const float ndcY = 1.0f - 2.0f * (float(y) + 0.5f) / float(height);
    const glm::vec3 dirView(ndcX * tanHalfFov * aspect, ndcY * tanHalfFov, -1.0f);
    return worldFromView * dirView;
  }
};

void checkFrame(const Frame& frame, size_t lightCount) {
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  if (frame.width <= 0 || frame.height <= 0 || frame.position.size() != pixels || frame.normal.size() != pixels ||
      frame.meshId.size() != pixels || frame.primitiveId.size() != pixels) {
    throw InputError("ground truth: the frame has no complete G-buffer planes");
  }
  if (lightCount > 0xffff) throw InputError("ground truth: too many lights");
}

void checkOptions(const TruthOptions& options) {
  if (!(options.lightRadius >= 0.0f) || !std::isfinite(options.lightRadius))
    throw InputError("ground truth: the light radius must be finite and >= 0");
  if (options.areaSamples < 1 || options.areaSamples > 65536)
    throw InputError("ground truth: area samples must be in [1, 65536]");
  if (options.aoSamples < 0 || options.aoSamples > 65536)
    throw InputError("ground truth: ambient-occlusion samples must be in [0, 65536]");
  if (!(options.aoDistance > 0.0f)) throw InputError("ground truth: the ambient-occlusion distance must be > 0");
  if (options.threads < 0) throw InputError("ground truth: threads must be >= 0");
  if (options.reflectionBounces < 1 || options.reflectionBounces > 16)
    throw InputError("ground truth: reflection bounces must be in [1, 16]");
  if (!(options.mirrorOpacity >= 0.0f && options.mirrorOpacity <= 1.0f))
    throw InputError("ground truth: the mirror opacity must be in [0, 1]");
}

uint16_t saturate16(size_t n) { return uint16_t(std::min<size_t>(n, 0xffff)); }

}  // namespace

void traceReflectionsOf(const Frame& frame, TruthOptions& options) {
  options.reflections = !frame.reflection.empty();
  options.mirrorMeshes = options.reflections ? frame.mirrorMeshes : std::vector<int32_t>{};
  options.reflectionBounces = std::max(1, frame.reflectionDepth);
  options.mirrorOpacity = frame.mirrorOpacity;
}

struct GroundTruth::Impl {
  explicit Impl(const Scene& scene) : scene(scene), embree(scene) {}
  const Scene& scene;
  EmbreeScene embree;
};

namespace {

// What a camera-semantics ray from `org` along `dir` sees, shaded as the
// G-buffer and shadeLambert shade a surface: base color (and texture at the
// interpolated TEXCOORD_0) times the Lambert irradiance of the interpolated
// shading normal (reversed on a back face) with hard shadow rays. A mirror
// hit with bounces left shows its own reflection under its shading.
glm::vec3 mirrorRadiance(const Scene& scene, const EmbreeScene& embree, std::span<const Light> lights,
                         const TruthOptions& options, glm::vec3 org, glm::vec3 dir, RayOrigin origin, int bounces,
                         std::vector<float>& visibility, uint64_t& rays) {
  const ShadingOptions shading;
  const RayHit hit = embree.closest(org, dir, 0.0f, kInfinity, RaySemantics::Camera, origin);
  ++rays;
  if (hit.mesh < 0) return glm::vec3(shading.background);
  const MeshInstance& mesh = scene.meshes[size_t(hit.mesh)];
  const Material& material = scene.materialOf(mesh);
  const uint32_t* corner = &mesh.indices[3 * size_t(hit.primitive)];
  const float w0 = 1.0f - hit.u - hit.v;
  const glm::vec3 q = org + hit.t * dir;
  glm::vec4 albedo = material.baseColorFactor;
  const int texture = material.baseColorTexture;
  if (texture >= 0 && size_t(texture) < scene.textures.size() && !mesh.texcoords.empty()) {
    const glm::vec2 uv = w0 * mesh.texcoords[corner[0]] + hit.u * mesh.texcoords[corner[1]] +
                         hit.v * mesh.texcoords[corner[2]];
    albedo *= scene.textures[size_t(texture)].sample(uv);
  }
  glm::vec3 normal = w0 * mesh.normals[corner[0]] + hit.u * mesh.normals[corner[1]] + hit.v * mesh.normals[corner[2]];
  const float length = glm::length(normal);
  glm::vec3 face = embree.faceNormal(hit.mesh, hit.primitive);
  face = glm::length(face) > 0.0f ? glm::normalize(face) : glm::vec3(0, 1, 0);
  if (glm::dot(face, dir) > 0.0f) face = -face;
  normal = length > 0.0f ? normal / length : face;
  if (!hit.frontFacesRay) normal = -normal;
  const RayOrigin at{hit.mesh, hit.primitive};
  visibility.assign(lights.size(), 1.0f);  // the row's buffer: free again once the color is made
  for (size_t l = 0; l < lights.size(); ++l) {
    const LightRay ray = centreRay(lights[l], q);
    if (!ray.valid) continue;
    ++rays;
    if (embree.occluded(q, ray.dir, ray.tfar, at)) visibility[l] = 0.0f;
  }
  glm::vec3 color = glm::vec3(albedo) * lambertIrradiance(lights, q, normal, visibility.data(), shading.ambient);
  const bool mirror = std::find(options.mirrorMeshes.begin(), options.mirrorMeshes.end(), hit.mesh) !=
                      options.mirrorMeshes.end();
  if (mirror && bounces > 1) {
    const glm::vec3 next = dir - 2.0f * glm::dot(dir, face) * face;
    const glm::vec3 seen =
        mirrorRadiance(scene, embree, lights, options, q, next, at, bounces - 1, visibility, rays);
    color = (1.0f - options.mirrorOpacity) * seen + options.mirrorOpacity * color;
  }
  return color;
}

}  // namespace

GroundTruth::GroundTruth(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
GroundTruth::~GroundTruth() = default;

TruthFrame TruthFrame::allLit(int width, int height, int lightCount) {
  const size_t pixels = size_t(width) * size_t(height), slots = pixels * size_t(lightCount);
  TruthFrame truth;
  truth.width = width;
  truth.height = height;
  truth.lightCount = lightCount;
  truth.visibility.assign(slots, 1.0f);
  truth.blockerMesh.assign(slots, -1);
  truth.blockerPrimitive.assign(slots, -1);
  truth.blockerDistance.assign(slots, 0.0f);
  truth.crossingsLightFacing.assign(pixels, 0);
  truth.crossingsAwayFacing.assign(pixels, 0);
  truth.crossingsLight = lightCount > 0 ? 0 : -1;  // zero crossings, counted for light 0
  truth.primaryMismatch.assign(pixels, 0);
  return truth;
}

TruthFrame GroundTruth::compute(const Frame& frame, const Camera& camera, std::span<const Light> lights,
                                const TruthOptions& options) const {
  checkFrame(frame, lights.size());
  checkOptions(options);
  const EmbreeScene& embree = impl_->embree;
  const int width = frame.width, height = frame.height, lightCount = int(lights.size());
  const size_t pixels = size_t(width) * size_t(height);

  TruthFrame truth = TruthFrame::allLit(width, height, lightCount);
  if (options.reflections) {
    truth.reflectionHit.assign(pixels, glm::vec4(0.0f, 0.0f, 0.0f, -1.0f));
    truth.reflectionColor.assign(pixels, glm::vec4(0.0f));
  }
  if (options.aoSamples > 0) truth.ambientAccess.assign(pixels, 1.0f);
  std::vector<uint64_t> raysPerRow(size_t(height), 0);

  const CameraRays cameraRays(camera, width, height);
  const bool countCrossings =
      options.crossings && options.crossingsLight >= 0 && options.crossingsLight < lightCount;
  truth.crossingsLight = countCrossings ? options.crossingsLight : -1;

  auto tracePixel = [&](int x, int y, std::vector<RayHit>& hits, std::vector<float>& mirrorVisibility,
                        uint64_t& rays) {
    const size_t p = size_t(y) * size_t(width) + size_t(x);

    // Primary cross-check: Embree's first camera hit against the G-buffer's
    // triangle. Ids the truth scene lacks (a technique's own floor) disagree.
    const RayHit primary = embree.closest(camera.eye, cameraRays.dir(x, y), camera.nearPlane, camera.farPlane,
                                          RaySemantics::Camera, RayOrigin{});
    ++rays;
    const int32_t meshId = frame.meshId[p], primitiveId = frame.primitiveId[p];
    const bool covered = meshId >= 0 && frame.position[p].w > 0.0f;
    if (covered) {
      truth.primaryMismatch[p] = size_t(meshId) >= embree.meshCount() || primary.mesh != meshId ||
                                 primary.primitive != primitiveId;
    } else {
      truth.primaryMismatch[p] = primary.mesh >= 0;
      return;  // background: lit, no crossings, no reflection, open sky
    }

    const glm::vec3 pWorld(frame.position[p]);
    const RayOrigin origin{meshId, primitiveId};
    for (int l = 0; l < lightCount; ++l) {
      const Light& light = lights[size_t(l)];
      const size_t slot = p * size_t(lightCount) + size_t(l);
      const LightRay ray = centreRay(light, pWorld);
      if (!ray.valid) continue;  // the point is the light: lit

      // Hard visibility and the closest occluder. For the crossings' light
      // the collected hits give the crossings too (and an order-independent
      // closest occluder: hits are sorted by t, then ids).
      RayHit blocker;
      if (l == options.crossingsLight && countCrossings) {
        embree.allHits(pWorld, ray.dir, ray.tfar, origin, hits);
        ++rays;
        // Light-facing: the CCW front is seen from the light's side, so the
        // ray travelling towards the light meets the back of it.
        size_t facing = 0;
        for (const RayHit& hit : hits) facing += hit.frontFacesRay ? 0 : 1;
        truth.crossingsLightFacing[p] = saturate16(facing);
        truth.crossingsAwayFacing[p] = saturate16(hits.size() - facing);
        if (!hits.empty()) blocker = hits.front();
      } else {
        blocker = embree.closest(pWorld, ray.dir, 0.0f, ray.tfar, RaySemantics::Light, origin);
        ++rays;
      }
      if (blocker.mesh >= 0) {
        truth.visibility[slot] = 0.0f;
        truth.blockerMesh[slot] = blocker.mesh;
        truth.blockerPrimitive[slot] = blocker.primitive;
        truth.blockerDistance[slot] = blocker.t * ray.worldPerT;
      }

      // Area light: the fraction of stratified samples that reach it.
      if (options.lightRadius > 0.0f) {
        PixelRng rng(options.seed, p, uint32_t(l), SamplePurpose::AreaLight);
        int unoccluded = 0;
        for (int k = 0; k < options.areaSamples; ++k) {
          const LightRay sample = areaSampleRay(light, pWorld, options.lightRadius,
                                                stratifiedSample(k, options.areaSamples, rng));
          if (!sample.valid || !embree.occluded(pWorld, sample.dir, sample.tfar, origin)) ++unoccluded;
        }
        rays += uint64_t(options.areaSamples);
        truth.visibility[slot] = float(unoccluded) / float(options.areaSamples);
      }
    }

    // The normal the G-buffer recorded faces the camera: the side the
    // reflection and the occlusion hemisphere are on.
    glm::vec3 normal(frame.normal[p]);
    const float normalLength = glm::length(normal);
    if (!(normalLength > 0.0f)) return;
    normal /= normalLength;

    // Mirror ray: the first surface a camera ray would see after reflection.
    const bool isMirror = options.mirrorMeshes.empty() ||
                          std::find(options.mirrorMeshes.begin(), options.mirrorMeshes.end(), meshId) !=
                              options.mirrorMeshes.end();
    if (options.reflections && isMirror) {
      const glm::vec3 view = glm::normalize(pWorld - camera.eye);
      const glm::vec3 mirror = view - 2.0f * glm::dot(view, normal) * normal;
      const RayHit hit = embree.closest(pWorld, mirror, 0.0f, kInfinity, RaySemantics::Camera, origin);
      ++rays;
      if (hit.mesh >= 0) truth.reflectionHit[p] = glm::vec4(pWorld + hit.t * mirror, float(hit.mesh));
      const glm::vec3 color = mirrorRadiance(impl_->scene, embree, lights, options, pWorld, mirror, origin,
                                             options.reflectionBounces, mirrorVisibility, rays);
      truth.reflectionColor[p] = glm::vec4(color, 1.0f);
    }

    // Ambient occlusion: cosine-weighted rays, unoccluded within aoDistance.
    if (options.aoSamples > 0) {
      PixelRng rng(options.seed, p, 0, SamplePurpose::AmbientOcclusion);
      int open = 0;
      for (int k = 0; k < options.aoSamples; ++k) {
        const glm::vec3 dir = sampleCosineHemisphere(normal, stratifiedSample(k, options.aoSamples, rng));
        if (!embree.occluded(pWorld, dir, options.aoDistance, origin)) ++open;
      }
      rays += uint64_t(options.aoSamples);
      truth.ambientAccess[p] = float(open) / float(options.aoSamples);
    }
  };

  // Rows in parallel on a pool of the requested size (the rasterizer's kind,
  // raster/worker_pool.h); each row writes only its own pixels.
  raster::WorkerPool pool(options.threads);
  pool.parallelFor(size_t(height), [&](size_t row) {
    std::vector<RayHit> hits;
    std::vector<float> mirrorVisibility;
    uint64_t rays = 0;
    for (int x = 0; x < width; ++x) tracePixel(x, int(row), hits, mirrorVisibility, rays);
    raysPerRow[row] = rays;
  });
  for (const uint64_t rays : raysPerRow) truth.raysCast += rays;
  return truth;
}

}  // namespace sl::truth
