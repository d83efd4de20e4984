// Embree 3 device, scene and the filter that decides which hits count
// (see embree_scene.h). Call order as the Embree tutorials use it: device,
// scene, geometry (buffers, commit, attach), scene commit, then queries.
#include "pipeline/truth/embree_scene.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <string>

#include <embree3/rtcore.h>

#include "pipeline/errors.h"

namespace sl::truth {

namespace {

// What the filter needs of one mesh: a copy of its triangles (Embree keeps
// its own copy for traversal) and of the material's visibility rules.
struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  bool blended = false;      // left out of the G-buffer
  bool doubleSided = false;  // back faces not culled for camera rays
  bool masked = false;
  float alphaFactor = 1.0f;  // baseColorFactor.a
  float alphaCutoff = 0.5f;
  std::vector<glm::vec2> texcoords;            // masked meshes only
  std::shared_ptr<const Texture> baseTexture;  // masked meshes only, may be null

  glm::vec3 vertex(uint32_t primitive, int corner) const { return positions[indices[3 * size_t(primitive) + size_t(corner)]]; }
};

// The extended intersection context: Embree hands &context back to the
// filter, so it must be the first member (standard layout).
struct Query {
  RTCIntersectContext context;
  const EmbreeScene::Impl* impl = nullptr;
  RaySemantics semantics = RaySemantics::Light;
  RayOrigin origin;
  // The own triangle's plane, for the coplanar rule (valid when hasPlane).
  bool hasPlane = false;
  glm::dvec3 planePoint{0.0}, planeNormal{0.0};
  // Non-null: record every counted hit and reject it, so traversal goes on.
  std::vector<RayHit>* collect = nullptr;
};

void filterHits(const RTCFilterFunctionNArguments* args);

}  // namespace

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<MeshData> meshes;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // Whether a candidate hit counts for this query (embree_scene.h).
  bool counts(const Query& query, uint32_t geomID, uint32_t primID, float u, float v, const glm::vec3& dir) const {
    const MeshData& mesh = meshes[geomID];
    if (int32_t(geomID) == query.origin.mesh && int32_t(primID) == query.origin.primitive) return false;
    const glm::vec3 a = mesh.vertex(primID, 0), b = mesh.vertex(primID, 1), c = mesh.vertex(primID, 2);
    if (query.semantics == RaySemantics::Camera) {
      if (mesh.blended) return false;
      const bool front = glm::dot(glm::cross(b - a, c - a), dir) < 0.0f;
      if (!front && !mesh.doubleSided) return false;
    }
    if (query.hasPlane) {
      // Coplanar with the ray's own surface: only its origin's rounding.
      auto onPlane = [&](const glm::vec3& q) {
        return glm::dot(query.planeNormal, glm::dvec3(q) - query.planePoint) == 0.0;
      };
      if (onPlane(a) && onPlane(b) && onPlane(c)) return false;
    }
    if (mesh.masked) {
      // Embree's barycentrics: hit = (1 - u - v) a + u b + v c.
      float alpha = mesh.alphaFactor;
      if (mesh.baseTexture && !mesh.texcoords.empty()) {
        const size_t base = 3 * size_t(primID);
        const glm::vec2 uv = (1.0f - u - v) * mesh.texcoords[mesh.indices[base]] +
                             u * mesh.texcoords[mesh.indices[base + 1]] + v * mesh.texcoords[mesh.indices[base + 2]];
        alpha *= mesh.baseTexture->sample(uv).a;
      }
      if (alpha < mesh.alphaCutoff) return false;
    }
    return true;
  }

  void initQuery(Query& query, RaySemantics semantics, const RayOrigin& origin) const {
    rtcInitIntersectContext(&query.context);
    query.context.filter = &filterHits;
    query.impl = this;
    query.semantics = semantics;
    query.origin = origin;
    if (origin.mesh >= 0 && size_t(origin.mesh) < meshes.size() && origin.primitive >= 0 &&
        size_t(origin.primitive) < meshes[size_t(origin.mesh)].indices.size() / 3) {
      const MeshData& mesh = meshes[size_t(origin.mesh)];
      const glm::dvec3 a(mesh.vertex(uint32_t(origin.primitive), 0)), b(mesh.vertex(uint32_t(origin.primitive), 1)),
          c(mesh.vertex(uint32_t(origin.primitive), 2));
      query.planePoint = a;
      query.planeNormal = glm::cross(b - a, c - a);
      query.hasPlane = query.planeNormal != glm::dvec3(0.0);
    }
  }
};

namespace {

void filterHits(const RTCFilterFunctionNArguments* args) {
  const Query& query = *reinterpret_cast<const Query*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const uint32_t geomID = RTCHitN_geomID(args->hit, args->N, i);
    const uint32_t primID = RTCHitN_primID(args->hit, args->N, i);
    const glm::vec3 dir(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                        RTCRayN_dir_z(args->ray, args->N, i));
    const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    if (!query.impl->counts(query, geomID, primID, u, v, dir)) {
      args->valid[i] = 0;
      continue;
    }
    if (query.collect) {
      // The candidate's distance is in the ray's tfar during the filter.
      const MeshData& mesh = query.impl->meshes[geomID];
      const glm::vec3 a = mesh.vertex(primID, 0), b = mesh.vertex(primID, 1), c = mesh.vertex(primID, 2);
      RayHit hit;
      hit.t = RTCRayN_tfar(args->ray, args->N, i);
      hit.mesh = int32_t(geomID);
      hit.primitive = int32_t(primID);
      hit.frontFacesRay = glm::dot(glm::cross(b - a, c - a), dir) < 0.0f;
      query.collect->push_back(hit);
      args->valid[i] = 0;
    }
  }
}

void throwOnError(RTCDevice device, const char* step) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) throw InputError(std::string("Embree: ") + step + " failed (error " + std::to_string(int(error)) + ")");
}

RTCRay makeRay(const glm::vec3& org, const glm::vec3& dir, float tnear, float tfar) {
  RTCRay ray{};
  ray.org_x = org.x, ray.org_y = org.y, ray.org_z = org.z;
  ray.dir_x = dir.x, ray.dir_y = dir.y, ray.dir_z = dir.z;
  ray.tnear = tnear;
  ray.tfar = tfar;
  ray.time = 0.0f;
  ray.mask = 0xffffffffu;
  ray.id = 0;
  ray.flags = 0;
  return ray;
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  // Device and scene.
#if defined(__SANITIZE_THREAD__)
  // Under ThreadSanitizer (tools/tsan.sh) Embree builds its BVH on the
  // calling thread: its own oneTBB workers are not instrumented, so TSan
  // would take their reads of what this thread wrote for races.
  impl_->device = rtcNewDevice("threads=1");
#else
  impl_->device = rtcNewDevice(nullptr);
#endif
  if (!impl_->device) throw InputError("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_MEDIUM);

  // The materials' rules, and the textures masked materials sample.
  std::vector<std::shared_ptr<const Texture>> textures(scene.textures.size());
  impl_->meshes.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const MeshInstance& mesh = scene.meshes[m];
    const Material& material = scene.materialOf(mesh);
    MeshData& data = impl_->meshes[m];
    data.positions = mesh.positions;
    data.indices = mesh.indices;
    data.blended = material.alphaMode == Material::AlphaMode::Blend;
    data.doubleSided = material.doubleSided;
    data.masked = material.alphaMode == Material::AlphaMode::Mask;
    data.alphaFactor = material.baseColorFactor.a;
    data.alphaCutoff = material.alphaCutoff;
    const int texture = material.baseColorTexture;
    if (data.masked && texture >= 0 && size_t(texture) < scene.textures.size()) {
      if (!textures[size_t(texture)]) textures[size_t(texture)] = std::make_shared<Texture>(scene.textures[size_t(texture)]);
      data.baseTexture = textures[size_t(texture)];
      data.texcoords = mesh.texcoords;
    }

    // One triangle geometry per mesh, geomID = mesh index. Buffers made by
    // Embree (rtcSetNewGeometryBuffer) carry the padding its SSE loads need.
    if (mesh.triangleCount() == 0 || mesh.positions.empty()) continue;
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  3 * sizeof(float), mesh.positions.size()));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                    3 * sizeof(uint32_t), mesh.triangleCount()));
    throwOnError(impl_->device, "allocating geometry buffers");
    for (size_t v = 0; v < mesh.positions.size(); ++v)
      for (int c = 0; c < 3; ++c) vertices[3 * v + size_t(c)] = mesh.positions[v][c];
    std::copy(mesh.indices.begin(), mesh.indices.begin() + ptrdiff_t(3 * mesh.triangleCount()), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(impl_->scene, geometry, unsigned(m));
    rtcReleaseGeometry(geometry);
    throwOnError(impl_->device, "building geometry");
  }
  rtcCommitScene(impl_->scene);
  throwOnError(impl_->device, "building the scene");
}

EmbreeScene::~EmbreeScene() = default;

size_t EmbreeScene::meshCount() const { return impl_->meshes.size(); }

glm::vec3 EmbreeScene::faceNormal(int32_t mesh, int32_t primitive) const {
  const MeshData& data = impl_->meshes[size_t(mesh)];
  const glm::vec3 a = data.vertex(uint32_t(primitive), 0), b = data.vertex(uint32_t(primitive), 1),
                  c = data.vertex(uint32_t(primitive), 2);
  return glm::cross(b - a, c - a);
}

RayHit EmbreeScene::closest(const glm::vec3& org, const glm::vec3& dir, float tnear, float tfar,
                            RaySemantics semantics, const RayOrigin& origin) const {
  Query query;
  impl_->initQuery(query, semantics, origin);
  RTCRayHit rayhit{};
  rayhit.ray = makeRay(org, dir, tnear, tfar);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &query.context, &rayhit);
  RayHit hit;
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.t = rayhit.ray.tfar;
  hit.mesh = int32_t(rayhit.hit.geomID);
  hit.primitive = int32_t(rayhit.hit.primID);
  hit.frontFacesRay = glm::dot(faceNormal(hit.mesh, hit.primitive), dir) < 0.0f;
  hit.u = rayhit.hit.u;
  hit.v = rayhit.hit.v;
  return hit;
}

bool EmbreeScene::occluded(const glm::vec3& org, const glm::vec3& dir, float tfar, const RayOrigin& origin) const {
  Query query;
  impl_->initQuery(query, RaySemantics::Light, origin);
  RTCRay ray = makeRay(org, dir, 0.0f, tfar);
  rtcOccluded1(impl_->scene, &query.context, &ray);
  // Embree sets tfar to -inf when the ray is occluded.
  return ray.tfar < 0.0f;
}

void EmbreeScene::allHits(const glm::vec3& org, const glm::vec3& dir, float tfar, const RayOrigin& origin,
                          std::vector<RayHit>& hits) const {
  hits.clear();
  Query query;
  impl_->initQuery(query, RaySemantics::Light, origin);
  query.collect = &hits;
  RTCRayHit rayhit{};
  rayhit.ray = makeRay(org, dir, 0.0f, tfar);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &query.context, &rayhit);
  // A triangle referenced from several BVH leaves may be reported more than
  // once: keep one report per triangle, then order by distance.
  std::sort(hits.begin(), hits.end(), [](const RayHit& x, const RayHit& y) {
    return x.mesh != y.mesh ? x.mesh < y.mesh : x.primitive != y.primitive ? x.primitive < y.primitive : x.t < y.t;
  });
  hits.erase(std::unique(hits.begin(), hits.end(),
                         [](const RayHit& x, const RayHit& y) { return x.mesh == y.mesh && x.primitive == y.primitive; }),
             hits.end());
  std::sort(hits.begin(), hits.end(), [](const RayHit& x, const RayHit& y) {
    return x.t != y.t ? x.t < y.t : x.mesh != y.mesh ? x.mesh < y.mesh : x.primitive < y.primitive;
  });
}

}  // namespace sl::truth
