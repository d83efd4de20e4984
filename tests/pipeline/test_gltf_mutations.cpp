// Deterministic mutation of valid assets: every mutant either loads, with
// finite in-range geometry, or is refused with InputError. Nothing else may
// happen (crash, hang, other exception). Run under ASan/UBSan this also
// checks that no byte outside a buffer is read.
#include "gltf_fixture.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"
#include "pipeline/image_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

namespace sl {
namespace {

using test::GltfBuilder;
using test::TempDir;

// Enough mutants to reach every header field and table of the small assets
// many times over, few enough to run in about a second. Soak runs set
// SHADOWLAB_MUTANTS (e.g. 20000, under ASan).
int mutantsPerAsset() {
  const char* value = std::getenv("SHADOWLAB_MUTANTS");
  return value ? std::max(1, std::atoi(value)) : 400;
}

GltfBuilder texturedCube() {
  TempDir dir;
  writePng(dir.path() / "t.png", ImageRgba8{2, 2, std::vector<uint8_t>(16, 200)});
  const std::vector<uint8_t> png = test::readBytes(dir.path() / "t.png");
  GltfBuilder asset = test::cubeAsset({{"translation", {0, 1, 0}}});
  asset.json()["images"] = {{{"bufferView", asset.bufferView(png.data(), png.size())}, {"mimeType", "image/png"}}};
  asset.json()["textures"] = {{{"source", 0}}};
  asset.json()["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  asset.json()["meshes"][0]["primitives"][0]["material"] = 0;
  return asset;
}

void checkLoadedOrRefused(const std::filesystem::path& file, const std::string& what) {
  try {
    const Scene scene = loadGltf(file);
    for (const MeshInstance& mesh : scene.meshes) {
      ASSERT_EQ(mesh.normals.size(), mesh.positions.size()) << what;
      for (uint32_t index : mesh.indices) ASSERT_LT(index, mesh.positions.size()) << what;
      for (const glm::vec3& p : mesh.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z)) << what;
    }
  } catch (const InputError&) {
    // refused: fine
  }
}

// Overwrites 1 to 8 random bytes (GLB: anywhere, headers and binary chunk included).
TEST(GltfMutations, GlbByteFlipsLoadOrRefuse) {
  TempDir dir;
  const std::vector<uint8_t> original = texturedCube().glb();
  std::mt19937 random(20240601);  // fixed seed: the same mutants every run
  for (int mutant = 0; mutant < mutantsPerAsset(); ++mutant) {
    std::vector<uint8_t> bytes = original;
    const int flips = 1 + int(random() % 8);
    for (int k = 0; k < flips; ++k) bytes[random() % bytes.size()] = uint8_t(random());
    checkLoadedOrRefused(dir.write("m.glb", bytes), "glb mutant " + std::to_string(mutant));
  }
}

// Replaces numbers in the JSON with extreme values, so each index, count,
// offset and stride is tried out of range, negative, huge and fractional.
TEST(GltfMutations, GltfNumberMutationsLoadOrRefuse) {
  TempDir dir;
  const GltfBuilder asset = texturedCube();
  asset.writeGltf(dir.path(), "base");
  const std::vector<uint8_t> raw = test::readBytes(dir.path() / "base.gltf");
  const std::string json(raw.begin(), raw.end());
  std::vector<size_t> numberStarts;
  for (size_t i = 0; i < json.size(); ++i)
    if ((std::isdigit(static_cast<unsigned char>(json[i])) || json[i] == '-') && i > 0 &&
        !std::isalnum(static_cast<unsigned char>(json[i - 1])) && json[i - 1] != '.')
      numberStarts.push_back(i);
  ASSERT_GT(numberStarts.size(), 20u);

  const char* replacements[] = {"0",     "1",     "-1",         "3",          "4",           "7",
                                "255",   "65535", "4294967295", "2147483647", "-2147483648", "18446744073709551615",
                                "1e300", "0.5",   "1048576",    "12",         "24"};
  std::mt19937 random(7);
  for (int mutant = 0; mutant < mutantsPerAsset(); ++mutant) {
    const size_t start = numberStarts[random() % numberStarts.size()];
    size_t end = start + 1;
    while (end < json.size() && (std::isdigit(static_cast<unsigned char>(json[end])) || json[end] == '.' ||
                                 json[end] == 'e' || json[end] == '-' || json[end] == '+'))
      ++end;
    const std::string mutated =
        json.substr(0, start) + replacements[random() % std::size(replacements)] + json.substr(end);
    checkLoadedOrRefused(dir.write("base.gltf", mutated), "json mutant " + std::to_string(mutant));
  }
}

}  // namespace
}  // namespace sl
