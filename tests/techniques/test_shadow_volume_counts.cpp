// shadow-volume, count for count: small analytic configurations whose
// stencil value at chosen pixels is written down by hand (issue 6, "the
// stencil-counting unit tests"), omnidirectional point lights in the
// frustum and behind the camera, and the 8-bit stencil's wrap.
//
// The analytic scenes: a floor (y = 0) and axis-aligned boxes above it, lit
// by a directional light straight down. A floor point's ray to the light is
// then vertical, and the volumes it lies in are those of the boxes whose
// footprint (x, z rectangle) holds it, whatever their heights:
//   silhouette  one closed volume per such box;
//   triangles   one: the top face's triangle above the point faces the
//               light, the bottom faces away, the sides are edge-on (no volume);
//   general     two: every triangle crossed, top and bottom.
// Each probe names a floor point and the number k of boxes above it, by
// hand; its expected stencil is k, k or 2k. Probes lie at least 0.3 world
// units from every footprint edge (0.4 from edges across the view, where
// the floor's pixels are longer) and from the top faces' diagonals (where
// the triangles mode's two volumes of one face meet): at least 2 pixels at
// these cameras (the pixel spacing is noted per camera), so every pixel of
// the 3 x 3 block around the probe's (what expectCount reads) has the
// probe's count. The probe pixel is the floor point projected by the
// camera's clipFromWorld (probePixel), and the test checks that the
// G-buffer saw the floor there, within 0.1 of the point.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "square_occluder_scene.h"
#include "technique_test_util.h"
#include "techniques/shadow_volumes/shadow_volume.h"
#include "techniques/shadow_volumes/volume_geometry.h"
#include "techniques/unshadowed.h"

namespace sl {
namespace {

using volumes::VolumeMode;

constexpr int kWidth = 160, kHeight = 100;
constexpr int kFloor = 0;  // the floor's mesh id in every scene here

// ---- Scenes ------------------------------------------------------------------------

struct Box {
  glm::vec3 lo, hi;
};

Light sunStraightDown() {
  Light sun;
  sun.type = Light::Type::Directional;
  sun.name = "sun";
  sun.direction = {0.0f, -1.0f, 0.0f};
  return sun;
}

Light lamp(const glm::vec3& pWorld) {
  Light light;
  light.type = Light::Type::Point;
  light.name = "lamp";
  light.position = pWorld;
  light.intensity = 40.0f;
  return light;
}

// Floor [-40, 40]^2 at y = 0 (mesh 0), then one mesh per box (single-sided:
// back faces culled in the G-buffer).
Scene boxScene(const std::vector<Box>& boxes, const Camera& camera, const Light& light) {
  Scene scene;
  for (const glm::vec3 colour : {glm::vec3(0.7f), glm::vec3(0.8f, 0.3f, 0.2f)}) {
    Material material;
    material.baseColorFactor = glm::vec4(colour, 1.0f);
    material.metallicFactor = 0.0f;
    scene.materials.push_back(material);
  }
  MeshInstance floor = test::square_occluder_detail::named("floor", 0);
  test::square_occluder_detail::addQuad(floor, {{{-40, 0, -40}, {40, 0, -40}, {40, 0, 40}, {-40, 0, 40}}}, {0, 1, 0});
  scene.meshes.push_back(floor);
  for (const Box& box : boxes) {
    MeshInstance mesh = test::square_occluder_detail::named("box", 1);
    test::square_occluder_detail::addBox(mesh, box.lo, box.hi);
    scene.meshes.push_back(mesh);
  }
  scene.cameras = {camera};
  scene.lights = {light};
  scene.updateBounds();
  return scene;
}

// The camera of most analytic cases: 2.5 above the floor, pitched 30 degrees
// down towards the origin. Every view ray goes down from below the boxes
// (whose bottoms are at y >= 3): the image is floor only, and the volumes
// reach it from casters outside the frustum. The floor in view runs from
// z = 2.41 (bottom row, 52.5 degrees down) to z = -14.7 (top row); near the
// origin a pixel spans 0.04 in x and 0.08 in z (at z = -2: 0.06 and 0.17).
Camera cameraBelowTheBoxes() {
  Camera camera;
  camera.eye = {0.0f, 2.5f, 4.33f};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.fovYDegrees = 45.0f;
  camera.nearPlane = 0.1f;
  camera.farPlane = 100.0f;
  return camera;
}

// ---- Rendering and reading probes --------------------------------------------------

FrameRequest requestFor(const Scene& scene) { return test::smallRequest(scene, kWidth, kHeight); }

Frame render(const Scene& scene, const std::vector<std::string>& sets) {
  const Technique* technique = findTechnique("shadow-volume");
  RenderContext context({2, 32});
  return technique->render(context, requestFor(scene), technique->parse(sets));
}

std::vector<std::string> settings(const std::string& counting, const std::string& volume,
                                  const std::string& eyeCorrection = "1") {
  return {"counting=" + counting, "volume=" + volume, "eye_correction=" + eyeCorrection};
}

// Pixel (x, y) from the top of the image whose centre sees pWorld: the
// camera's projection, the viewport (y_ndc = +1 is row 0,
// raster/conventions.h), and the pixel holding that window position.
std::pair<int, int> probePixel(const Scene& scene, const glm::dvec3& pWorld) {
  const glm::dvec4 pClip = glm::dmat4(cameraClipFromWorld(requestFor(scene))) * glm::dvec4(pWorld, 1.0);
  const glm::dvec2 ndc = glm::dvec2(pClip) / pClip.w;
  return {int(std::floor((ndc.x + 1.0) * 0.5 * kWidth)), int(std::floor((1.0 - ndc.y) * 0.5 * kHeight))};
}

size_t pixelIndex(int x, int y) { return size_t(y) * size_t(kWidth) + size_t(x); }

struct Probe {
  glm::dvec3 pWorld;  // a floor point
  int boxes;          // boxes whose footprint holds it: written by hand
};

// Volumes per box above a floor point, for a light straight down (see the
// top of the file).
int perBox(const std::string& volume) { return volume == "general" ? 2 : 1; }

// The probe's pixel sees the floor near its point, and every pixel of the
// 3 x 3 block around it holds `expected` (modulo 256) and is lit exactly
// where that is 0.
void expectCount(const Scene& scene, const Frame& frame, const Probe& probe, int expected, const std::string& what) {
  const auto [x, y] = probePixel(scene, probe.pWorld);
  ASSERT_TRUE(x >= 1 && y >= 1 && x + 1 < kWidth && y + 1 < kHeight) << what << ": probe outside the image";
  const size_t p = pixelIndex(x, y);
  ASSERT_EQ(frame.meshId[p], kFloor) << what << ": the probe does not see the floor";
  ASSERT_LT(glm::distance(glm::dvec3(frame.position[p]), probe.pWorld), 0.1) << what;
  const uint8_t want = uint8_t(unsigned(expected) & 0xFFu);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const size_t q = pixelIndex(x + dx, y + dy);
      EXPECT_EQ(int(frame.stencil[q]), int(want)) << what << " at pixel " << x + dx << "," << y + dy;
      EXPECT_EQ(frame.visibility[q], want == 0 ? 1.0f : 0.0f) << what << " at pixel " << x + dx << "," << y + dy;
    }
  }
}

// ---- The analytic cases ------------------------------------------------------------

struct AnalyticCase {
  std::string name;
  Scene scene;
  std::vector<Probe> probes;
  int eyeBoxes = 0;  // boxes whose footprint holds the eye (and that lie above it): by hand
};

// One box C = [-1, 1] x [3, 3.5] x [-1, 1]; its top's diagonal is x = z.
AnalyticCase oneBox() {
  AnalyticCase c{"one box", boxScene({{{-1, 3, -1}, {1, 3.5f, 1}}}, cameraBelowTheBoxes(), sunStraightDown()), {}};
  c.probes = {
      {{0.3, 0, -0.4}, 1},   // under C, 0.5 from its diagonal
      {{1.6, 0, 0.2}, 0},    // 0.6 beside C in x
      {{-0.2, 0, 1.6}, 0},   // 0.6 in front of C (nearer the eye)
      {{-0.3, 0, -1.6}, 0},  // 0.6 behind C
  };
  return c;
}

// Nested: N1 = [-2, 2] x [3, 4] x [-2, 2] holds N2 = [-0.8, 0.8] x [3.3, 3.7]
// x [-0.8, 0.8]; both tops' diagonals are x = z.
AnalyticCase nestedBoxes() {
  AnalyticCase c{"nested boxes",
                 boxScene({{{-2, 3, -2}, {2, 4, 2}}, {{-0.8f, 3.3f, -0.8f}, {0.8f, 3.7f, 0.8f}}},
                          cameraBelowTheBoxes(), sunStraightDown()),
                 {}};
  c.probes = {
      {{0.3, 0, -0.3}, 2},   // under both
      {{1.4, 0, 0.3}, 1},    // under N1 only: 0.6 from N2's and N1's x edges
      {{-0.3, 0, 1.4}, 1},   // under N1 only: 0.6 in front of N2
      {{-2.6, 0, 0.5}, 0},   // 0.6 beside N1
  };
  return c;
}

// Overlapping: O1 = [-2, 0.5] x [3, 3.6] x [-1.5, 1.5] and O2 = [-0.5, 2] x
// [3.3, 3.9] x [-1, 2] intersect; their tops' diagonals are x = -2 + (z +
// 1.5) 2.5/3 and x = -0.5 + (z + 1) 2.5/3 (-0.5 and 0.58 at z = 0.3).
AnalyticCase overlappingBoxes() {
  AnalyticCase c{"overlapping boxes",
                 boxScene({{{-2, 3, -1.5f}, {0.5f, 3.6f, 1.5f}}, {{-0.5f, 3.3f, -1}, {2, 3.9f, 2}}},
                          cameraBelowTheBoxes(), sunStraightDown()),
                 {}};
  c.probes = {
      {{0.0, 0, 0.3}, 2},    // under both
      {{-1.3, 0, 0.3}, 1},   // O1 only
      {{1.3, 0, 0.3}, 1},    // O2 only
      {{2.6, 0, 0.3}, 0},    // beside both
      {{-0.2, 0, -2.1}, 0},  // behind both
  };
  return c;
}

// The eye (0, 2.5, 4.33) under E1 = [-2, 0.5] x [3, 3.3] x [-1, 6]: inside
// its volume. E1's top diagonal: x = -2 + (z + 1) 2.5/7.
AnalyticCase eyeInsideOne() {
  AnalyticCase c{"eye inside one volume",
                 boxScene({{{-2, 3, -1}, {0.5f, 3.3f, 6}}}, cameraBelowTheBoxes(), sunStraightDown()),
                 {},
                 1};
  c.probes = {
      {{-1.0, 0, 0.5}, 1},   // under E1, 0.46 from its diagonal
      {{-1.5, 0, 1.8}, 1},   // under E1, 0.5 from its diagonal
      {{1.2, 0, 0.5}, 0},    // 0.7 beside E1
      {{-0.5, 0, -1.6}, 0},  // 0.6 behind E1
  };
  return c;
}

// The eye under T1 = [-2, 0.5] x [3, 3.3] x [-1, 6] and T2 = [-0.5, 2] x
// [3.5, 3.8] x [0, 6]: inside two volumes. Diagonals: T1's x = -2 + (z + 1)
// 2.5/7, T2's x = -0.5 + z 2.5/6.
AnalyticCase eyeInsideTwo() {
  AnalyticCase c{"eye inside two volumes",
                 boxScene({{{-2, 3, -1}, {0.5f, 3.3f, 6}}, {{-0.5f, 3.5f, 0}, {2, 3.8f, 6}}}, cameraBelowTheBoxes(),
                          sunStraightDown()),
                 {},
                 2};
  c.probes = {
      {{-0.1, 0, 1.8}, 2},   // under both: 0.4 from T2's x edge, 0.35 from its diagonal
      {{-1.2, 0, 0.3}, 1},   // T1 only
      {{0.0, 0, -0.5}, 1},   // T1 only: 0.5 behind T2's edge z = 0
      {{1.2, 0, 1.0}, 1},    // T2 only
      {{1.2, 0, -0.6}, 0},   // neither
      {{-2.6, 0, 0.5}, 0},   // neither
  };
  return c;
}

// A box straddling the near plane: the camera 10 above the floor looking
// straight down (image up is -z; a pixel spans 0.083), near plane 7.5 (y =
// 2.5). S1 = [-1.5, 1.5] x [2, 3] x [-1, 1] is cut by it: its top is clipped
// away and the rest shows its back faces (culled), so the floor under it is
// seen, in its shadow. S2 = [2.5, 4.5] x [5, 6] x [-1, 1] lies wholly in
// front of the near plane: no pixel of it, but its volume darkens the floor.
// The eye is above both, in no volume. Diagonals: S1's x = 1.5 z, S2's x =
// 3.5 + z.
AnalyticCase straddlingTheNearPlane() {
  Camera camera;
  camera.eye = {0.0f, 10.0f, 0.0f};
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.up = {0.0f, 0.0f, -1.0f};
  camera.nearPlane = 7.5f;
  camera.farPlane = 100.0f;
  AnalyticCase c{"box straddling the near plane",
                 boxScene({{{-1.5f, 2, -1}, {1.5f, 3, 1}}, {{2.5f, 5, -1}, {4.5f, 6, 1}}}, camera, sunStraightDown()),
                 {}};
  c.probes = {
      {{0.6, 0, -0.4}, 1},   // under S1
      {{-0.8, 0, 0.5}, 1},   // under S1
      {{3.2, 0, 0.4}, 1},    // under S2
      {{2.0, 0, 0.0}, 0},    // between them
      {{0.0, 0, 1.6}, 0},    // beside S1
      {{-2.2, 0, -0.5}, 0},  // beside S1
  };
  return c;
}

std::vector<AnalyticCase> analyticCases() {
  return {oneBox(), nestedBoxes(), overlappingBoxes(), eyeInsideOne(), eyeInsideTwo(), straddlingTheNearPlane()};
}

const char* const kVolumes[] = {"triangles", "silhouette", "general"};

// The CPU's eye count (the z-pass correction) over the scene's meshes.
int eyeVolumes(const Scene& scene, const std::string& volume) {
  const volumes::ExtrusionLight light = volumes::extrusionLightOf(scene.lights[0]);
  int count = 0;
  for (const MeshInstance& mesh : scene.meshes)
    count += volumes::volumesContaining(volumes::weldMesh(mesh.positions, mesh.indices), light,
                                        volumes::volumeModeFromName(volume), glm::dvec3(scene.cameras[0].eye));
  return count;
}

TEST(ShadowVolumeCount, EyeVolumesOnTheCpu) {
  for (const AnalyticCase& c : analyticCases()) {
    for (const std::string volume : kVolumes) {
      // The eye's ray straight up meets the boxes above it: one closed volume
      // or top triangle each, or two triangles each for the general method.
      EXPECT_EQ(eyeVolumes(c.scene, volume), c.eyeBoxes * perBox(volume)) << c.name << ", " << volume;
    }
  }
}

// z-fail counts behind the surface, to infinity: the eye's place does not
// matter, every probe holds its hand count. Mixed gives z-fail's counts.
TEST(ShadowVolumeCount, ZFailAndMixedCountExactlyInEveryCase) {
  for (const AnalyticCase& c : analyticCases()) {
    for (const std::string volume : kVolumes) {
      for (const std::string counting : {"zfail", "mixed"}) {
        const Frame frame = render(c.scene, settings(counting, volume));
        for (const Probe& probe : c.probes)
          expectCount(c.scene, frame, probe, probe.boxes * perBox(volume), c.name + ", " + counting + " " + volume);
      }
    }
  }
}

// z-pass counts the faces between the eye and the surface: the surface's
// count minus the eye's. Started at the eye's count (eye_correction=1) it
// is exact; started at 0 it is off by minus the volumes holding the eye,
// modulo 256: the eye inside one general-method box (2 triangles) leaves
// 254 on the lit floor and 0 under the box (lit, wrongly).
TEST(ShadowVolumeCount, ZPassIsOffByTheEyesVolumesUnlessCorrected) {
  for (const AnalyticCase& c : analyticCases()) {
    for (const std::string volume : kVolumes) {
      const Frame corrected = render(c.scene, settings("zpass", volume, "1"));
      const Frame uncorrected = render(c.scene, settings("zpass", volume, "0"));
      for (const Probe& probe : c.probes) {
        const int right = probe.boxes * perBox(volume), eye = c.eyeBoxes * perBox(volume);
        expectCount(c.scene, corrected, probe, right, c.name + ", zpass corrected " + volume);
        expectCount(c.scene, uncorrected, probe, right - eye, c.name + ", zpass uncorrected " + volume);
      }
    }
  }
}

// ---- Point lights ------------------------------------------------------------------

// Two boxes A = [1.5, 2.5] x [0.5, 1.5] x [-0.5, 0.5] and B, its mirror in
// x, on a floor; the camera at (0, 6, 8) looks at (0, 0.5, 0) (a pixel
// spans about 0.09 at the probes in front, 0.13 at those behind the boxes).
Scene pointLightScene(const glm::vec3& lampWorld) {
  Camera camera;
  camera.eye = {0.0f, 6.0f, 8.0f};
  camera.target = {0.0f, 0.5f, 0.0f};
  camera.farPlane = 100.0f;
  return boxScene({{{1.5f, 0.5f, -0.5f}, {2.5f, 1.5f, 0.5f}}, {{-2.5f, 0.5f, -0.5f}, {-1.5f, 1.5f, 0.5f}}}, camera,
                  lamp(lampWorld));
}

// A floor point Q's segment to the lamp L is Q + s (L - Q), s in [0, 1]; it
// passes through a box where the s-intervals of its three slabs overlap.
// A segment through a closed convex box crosses one face facing the lamp
// and one facing away: silhouette 1, general 2 (as perBox).
struct PointCase {
  std::string name;
  glm::vec3 lampWorld;
  bool behindTheCamera = false;
  std::vector<Probe> probes;  // `boxes`: boxes the segment to the lamp passes through
};

std::vector<PointCase> pointCases() {
  return {
      // L = (0, 2.5, 0): in the frustum (11 degrees above the image centre),
      // between the boxes, above their tops.
      {"lamp in the frustum between the boxes",
       {0.0f, 2.5f, 0.0f},
       false,
       {
           // Q = (3.5, 0, 0.2): x in A for s in [0.29, 0.57], y for [0.2, 0.6], z
           // always: through A's faces x = 2.5 (away) and x = 1.5 (facing).
           // The shadow at this z spans x in [1.88, 6.25], |z| <= 1.17.
           {{3.5, 0, 0.2}, 1},
           // Q = (-3, 0, -0.3): x in B for s in [0.17, 0.5], y for [0.2, 0.6].
           {{-3.0, 0, -0.3}, 1},
           // Below the lamp, and beside A's shadow: the segment stays at |x| < 1.5.
           {{0.0, 0, 0.0}, 0},
           {{0.8, 0, 1.5}, 0},
       }},
      // L = (0, 4, 12): behind the camera (its offset from the eye, (0, -2,
      // 4), has a negative dot product with the view direction (0, -5.5, -8)).
      {"lamp behind the camera",
       {0.0f, 4.0f, 12.0f},
       true,
       {
           // Q = (3, 0, -5.5): y in A for s in [0.125, 0.375], z for [0.286,
           // 0.343], where x = 3 (1 - s) is in [1.97, 2.14]: through A's
           // faces z = -0.5 (away) and z = 0.5 (facing). The camera's ray to
           // Q passes A's z range at y >= 2.2: Q is seen.
           {{3.0, 0, -5.5}, 1},
           {{-3.0, 0, -5.5}, 1},  // the mirror image, through B
           {{0.0, 0, -5.5}, 0},   // the segment stays at x = 0, between the boxes
       }},
  };
}

// Every tolerance of the truth comparisons (as in test_shadow_volume.cpp):
// pixels whose shadow ray grazes a volume edge may go either way; they lie
// on a true shadow boundary and are at most 0.1 % of the judged pixels.
constexpr double kEdgePixelShare = 0.001;

report::Classification judge(const Scene& scene, const Frame& frame, report::ExpectedStencil expected) {
  const FrameRequest request = requestFor(scene);
  const truth::TruthFrame truth = truth::GroundTruth(scene).compute(frame, request.camera, request.lights, {});
  report::ClassifyOptions options;
  options.contactDistance = report::contactDistanceFor(scene);
  options.expectedStencil = std::move(expected);
  return report::classify(frame, truth, request.lights, options);
}

report::ExpectedStencil expectedFor(const std::string& volume) {
  // Triangle and silhouette volumes hold the light-facing crossings, the
  // general method every crossing.
  return volume == "general" ? report::ExpectedStencil(report::expectedTriangleVolumes)
                             : report::ExpectedStencil(report::expectedClosedVolumes);
}

TEST(ShadowVolumeCount, PointLightsInTheFrustumAndBehindTheCamera) {
  for (const PointCase& c : pointCases()) {
    const Scene scene = pointLightScene(c.lampWorld);
    // Where the lamp is: in front of the camera and inside the image, or behind it.
    const glm::vec4 lampClip = cameraClipFromWorld(requestFor(scene)) * glm::vec4(c.lampWorld, 1.0f);
    if (c.behindTheCamera) {
      EXPECT_LT(lampClip.w, 0.0f) << c.name;
    } else {
      ASSERT_GT(lampClip.w, 0.0f) << c.name;
      EXPECT_LT(std::abs(lampClip.x / lampClip.w), 1.0f) << c.name;
      EXPECT_LT(std::abs(lampClip.y / lampClip.w), 1.0f) << c.name;
    }
    for (const std::string counting : {"zfail", "zpass"}) {
      for (const std::string volume : {"silhouette", "general"}) {
        const std::string what = c.name + ", " + counting + " " + volume;
        const Frame frame = render(scene, settings(counting, volume));
        for (const Probe& probe : c.probes) expectCount(scene, frame, probe, probe.boxes * perBox(volume), what);
        const report::Classification judged = judge(scene, frame, expectedFor(volume));
        EXPECT_GT(judged.counts.counted, 5000) << what;
        EXPECT_GT(judged.counts.correctShadowed, 300) << what;
        EXPECT_EQ(judged.counts.bias(), 0) << what << ": false pixels away from every shadow boundary";
        EXPECT_LE(double(judged.counts.aliasing()), kEdgePixelShare * double(judged.counts.counted)) << what;
        EXPECT_LE(double(judged.stencilCountErrors), kEdgePixelShare * double(judged.counts.counted)) << what;
      }
    }
  }
}

// ---- Stencil wrap ------------------------------------------------------------------

// Appends face f of `box` (addBox's order: x, y, z, each low side first;
// 4 vertices and 2 triangles per face) to `mesh`.
void appendFace(MeshInstance& mesh, const MeshInstance& box, uint32_t f) {
  const uint32_t first = uint32_t(mesh.positions.size());
  for (uint32_t v = 4 * f; v < 4 * f + 4; ++v) {
    mesh.positions.push_back(box.positions[v]);
    mesh.normals.push_back(box.normals[v]);
  }
  for (uint32_t i = 6 * f; i < 6 * f + 6; ++i) mesh.indices.push_back(first + box.indices[i] - 4 * f);
}

// 150 slabs [-1.5, 1.5] x [3, 3.2] x [z_i, z_i + 0.008], z_i = 1.2 - 0.02 i
// (i = 0..149: the row spans z in [-1.78, 1.208]), lined up along the view
// direction of cameraBelowTheBoxes, as one mesh (mesh 1); behind them F =
// [-1.5, 1.5] x [3, 3.2] x [-6, -3] (mesh 2). The floor under the row is
// sub-pixel stripes (not probed). Beyond the row, the eye ray to (0, 0,
// -2.4) passes through all 150 slab volumes in front of the floor (in
// through the faces over z_i + 0.008, out through those over z_i): 300
// faces for z-pass (silhouette; 600 quads drawn for the general method,
// multiplicity 2), the point itself in none. Before the row, the eye ray
// to (0, 0, 1.8) goes on below the floor through the same 150 volumes and
// F's: 302 faces (604) for z-fail. Under F, 1 volume.
// INCR_WRAP and DECR_WRAP count modulo 256 in any draw order. The mesh's
// face order makes a silhouette quad order in which a saturating stencil
// would fail: the slabs' faces at z_i (zHighFirst false) or at z_i + 0.008
// (true) are listed first, so their 150 silhouette quads are drawn before
// the other 150. z_i first: z-pass decrements 150 times (the eye ray leaves
// there) before it increments, running down to -150 (106). z_i + 0.008
// first: z-fail decrements 150 times (front faces behind the surface)
// before it increments.
Scene slabRow(bool zHighFirst) {
  constexpr uint32_t kTop = 3, kZLow = 4, kZHigh = 5;  // addBox's face indices
  const uint32_t firstZ = zHighFirst ? kZHigh : kZLow, lastZ = zHighFirst ? kZLow : kZHigh;
  std::vector<MeshInstance> slabs(150);
  for (size_t i = 0; i < slabs.size(); ++i) {
    const float z = 1.2f - 0.02f * float(i);
    test::square_occluder_detail::addBox(slabs[i], {-1.5f, 3.0f, z}, {1.5f, 3.2f, z + 0.008f});
  }
  // Every slab's faces but its top and last z face (the silhouette edges of
  // the first z face are met there), then every top, then the last z faces.
  MeshInstance row = test::square_occluder_detail::named("slab row", 1);
  for (const MeshInstance& slab : slabs)
    for (const uint32_t f : {0u, 1u, 2u, firstZ}) appendFace(row, slab, f);
  for (const MeshInstance& slab : slabs) appendFace(row, slab, kTop);
  for (const MeshInstance& slab : slabs) appendFace(row, slab, lastZ);
  Scene scene = boxScene({{{-1.5f, 3.0f, -6.0f}, {1.5f, 3.2f, -3.0f}}}, cameraBelowTheBoxes(), sunStraightDown());
  scene.meshes.insert(scene.meshes.begin() + 1, row);
  scene.updateBounds();
  return scene;
}

TEST(ShadowVolumeCount, WrappingCountsSurviveMoreThan255Faces) {
  const std::vector<Probe> probes = {
      {{0.0, 0, 1.8}, 0},    // before the row (0.6 from it): z-fail's ray crosses 302 faces behind it
      {{0.0, 0, -2.4}, 0},   // beyond the row (0.62 from it, 0.6 from F): z-pass's crosses 300
      {{0.0, 0, -3.8}, 1},   // under F, 0.8 inside it: z-pass's ray crosses 302
      {{0.6, 0, -2.4}, 0},
  };
  for (const bool zHighFirst : {false, true}) {
    const Scene scene = slabRow(zHighFirst);
    for (const std::string counting : {"zpass", "zfail"}) {
      for (const std::string volume : {"silhouette", "general"}) {
        const Frame frame = render(scene, settings(counting, volume));
        for (const Probe& probe : probes)
          expectCount(scene, frame, probe, probe.boxes * perBox(volume),
                      counting + " " + volume + (zHighFirst ? ", z_i + 0.008 first" : ", z_i first"));
      }
    }
  }
}

// 128 boxes stacked above the floor, [-1, 1] x [3 + 0.02 j, 3.01 + 0.02 j]
// x [-1, 1] (j = 0..127): under them the general method counts 2 x 128 =
// 256 triangles, which the 8-bit stencil holds as 0: lit, falsely. The
// silhouette and triangles modes count 128 there and are right. classify
// counts the pixels whose true count is a nonzero multiple of 256
// (Classification::stencilWrappedToZero); the technique's false light there
// is the 8-bit limit, classified as ordinary false light.
Scene stackOf128() {
  std::vector<Box> boxes;
  for (int j = 0; j < 128; ++j) {
    const float y = 3.0f + 0.02f * float(j);
    boxes.push_back({{-1.0f, y, -1.0f}, {1.0f, y + 0.01f, 1.0f}});
  }
  return boxScene(boxes, cameraBelowTheBoxes(), sunStraightDown());
}

// The stack's footprint on screen: the projected rectangle's area in pixels
// (shoelace formula over the projected corners) and its perimeter.
std::pair<double, double> footprintPixels(const Scene& scene) {
  const glm::dvec3 corners[4] = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  const glm::dmat4 clipFromWorld(cameraClipFromWorld(requestFor(scene)));
  glm::dvec2 window[4];
  for (int i = 0; i < 4; ++i) {
    const glm::dvec4 pClip = clipFromWorld * glm::dvec4(corners[i], 1.0);
    window[i] = {(pClip.x / pClip.w + 1.0) * 0.5 * kWidth, (1.0 - pClip.y / pClip.w) * 0.5 * kHeight};
  }
  double area = 0.0, perimeter = 0.0;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 a = window[i], b = window[(i + 1) % 4];
    area += a.x * b.y - b.x * a.y;
    perimeter += glm::distance(a, b);
  }
  return {std::abs(area) / 2.0, perimeter};
}

TEST(ShadowVolumeCount, CountsOf256ReadAsZeroAndAreReported) {
  const Scene scene = stackOf128();
  // Under the stack (0.5 from its tops' diagonal x = z), and 0.6 beside it.
  const Probe under{{0.3, 0, -0.4}, 128}, beside{{1.6, 0, 0.2}, 0};
  const auto [area, perimeter] = footprintPixels(scene);
  for (const std::string counting : {"zpass", "zfail"}) {
    for (const std::string volume : kVolumes) {
      const std::string what = counting + " " + volume;
      const Frame frame = render(scene, settings(counting, volume));
      // 128 or 256 (read as 0) under the stack.
      expectCount(scene, frame, under, under.boxes * perBox(volume), what);
      expectCount(scene, frame, beside, 0, what);
      const report::Classification judged = judge(scene, frame, expectedFor(volume));
      EXPECT_LE(double(judged.stencilCountErrors), kEdgePixelShare * double(judged.counts.counted)) << what;
      if (volume != "general") {
        // 128 volumes: no wrap, every pixel right away from the boundary.
        EXPECT_EQ(judged.stencilWrappedToZero, 0) << what;
        EXPECT_EQ(judged.counts.bias(), 0) << what;
        continue;
      }
      // Every floor pixel under the stack, and no other, holds 256
      // crossings: the projected footprint's area, give or take its
      // perimeter (pixels the edge cuts).
      EXPECT_NEAR(double(judged.stencilWrappedToZero), area, perimeter) << what;
      EXPECT_EQ(judged.stencilWrappedToZero, int64_t(judged.stencilWrappedToZeroPixels.size())) << what;
      const auto [x, y] = probePixel(scene, under.pWorld);
      EXPECT_TRUE(std::binary_search(judged.stencilWrappedToZeroPixels.begin(), judged.stencilWrappedToZeroPixels.end(),
                                     pixelIndex(x, y)))
          << what;
      // Each of them reads 0 and is false light (the 8-bit limit); they
      // are all of the false pixels but the edge share.
      int64_t wrappedFalseLight = 0;
      for (const size_t p : judged.stencilWrappedToZeroPixels) {
        EXPECT_EQ(frame.stencil[p], 0) << what;
        const report::PixelClass cls = judged.pixelClass[p];
        wrappedFalseLight += cls == report::PixelClass::FalseLightOther || cls == report::PixelClass::FalseLightContact;
      }
      EXPECT_EQ(wrappedFalseLight, judged.stencilWrappedToZero) << what;
      EXPECT_LE(double(judged.counts.falseTotal() - wrappedFalseLight),
                kEdgePixelShare * double(judged.counts.counted))
          << what;
    }
  }
}

}  // namespace
}  // namespace sl
