// The Khronos glTF-Validator test corpus through loadGltf.
//
// Each asset X has X.report.json, the validator's expected report. The loader
// is not a validator, so full agreement is not asserted (an invalid asset that
// still draws correctly may load). What is asserted:
//   - no asset crashes, hangs, or throws anything but InputError;
//   - every valid asset (issues.numErrors == 0) whose displayed scene has
//     triangles loads, except those in kExpectedRefusals, each with its
//     reason (unsupported features, tinygltf limits);
//   - valid assets whose displayed scene has nothing to draw are refused
//     (our contract: "no triangles to draw").
// "Displayed scene has triangles" is decided here from the JSON alone, not
// by the loader. A summary table is printed.
#include "gltf_fixture.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>

namespace sl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Valid assets with triangles to draw that are refused on purpose.
// Key: path below the corpus folder.
struct ExpectedRefusal {
  const char* reason;
  const char* messagePart;
};
// tinygltf 2.7 fails a .gltf whose buffer has no uri (ParseBuffer: "'uri' is
// missing from non binary glTF file buffer"); glTF allows it (§3.6.1.1,
// data supplied by other means), the validator reports it as unused data.
constexpr ExpectedRefusal kBufferWithoutUri = {"tinygltf 2.7 refuses a .gltf buffer without uri",
                                               "'uri' is missing from non binary glTF file buffer"};
const std::map<std::string, ExpectedRefusal> kExpectedRefusals = {
    {"ext/KHR_mesh_quantization/data/primitive/valid.gltf",
     {"requires KHR_mesh_quantization (integer positions), not supported", "requires extension KHR_mesh_quantization"}},
    {"base/data/root/named_objects.gltf", kBufferWithoutUri},
    {"base/data/root/unused_objects.gltf", kBufferWithoutUri},
};

// Invalid assets (numErrors > 0) that shadowlab knowingly loads, each with
// the reason the validator's error cannot make a render wrong or unsafe.
// Every other invalid asset must be refused; adding one here is a visible,
// reasoned one-line change.
const std::map<std::string, const char*> kKnowinglyAccepted = {
    {"base/data/node/node_skin_without_skinned_mesh.gltf",
     "a node names a skin but its mesh has no joints: skins are ignored (bind pose), the mesh draws as is"},
    {"base/data/node/node_weights_invalid.gltf",
     "node morph weights of the wrong length: morph targets are ignored (zero weights)"},
    {"base/data/skin/no_joints_in_scene.gltf",
     "a skin's joints are outside the scene: skins are ignored (bind pose)"},
};

// The JSON of a .gltf, or the JSON chunk of a .glb (glTF 2.0 §4).
std::optional<json> assetJson(const fs::path& file) {
  const std::vector<uint8_t> bytes = test::readBytes(file);
  std::string text(bytes.begin(), bytes.end());
  if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    if (20 + uint64_t(length) > bytes.size()) return std::nullopt;
    text = text.substr(20, length);
  }
  json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  return doc;
}

// Whether the scene to display (§3.5.1: `scene`, else scene 0, else all root
// nodes) instances a triangle primitive (mode 4, 5, 6) that has POSITION.
bool displaysTriangles(const json& doc) {
  try {
    const json nodes = doc.value("nodes", json::array());
    std::vector<int> stack;
    if (doc.contains("scenes") && !doc["scenes"].empty()) {
      const json& scene = doc["scenes"].at(doc.value("scene", 0));
      for (const json& root : scene.value("nodes", json::array())) stack.push_back(root.get<int>());
    } else {
      std::set<int> children;
      for (const json& node : nodes)
        for (const json& child : node.value("children", json::array())) children.insert(child.get<int>());
      for (int i = 0; i < int(nodes.size()); ++i)
        if (!children.count(i)) stack.push_back(i);
    }
    std::set<int> seen;
    while (!stack.empty()) {
      const int index = stack.back();
      stack.pop_back();
      if (!seen.insert(index).second) continue;
      const json& node = nodes.at(size_t(index));
      for (const json& child : node.value("children", json::array())) stack.push_back(child.get<int>());
      if (!node.contains("mesh")) continue;
      for (const json& primitive : doc["meshes"].at(node["mesh"].get<size_t>())["primitives"])
        if (primitive.value("mode", 4) >= 4 && primitive["attributes"].contains("POSITION")) return true;
    }
  } catch (const json::exception&) {
  }
  return false;
}

struct Outcome {
  std::string asset;
  int numErrors = 0;
  size_t reportTriangles = 0;  // validator's count over all meshes, not instances
  bool displaysTriangles = false;
  bool loaded = false;
  size_t triangles = 0;
  std::string message;
};

TEST(ValidatorCorpus, NoCrashAndValidAssetsLoad) {
  const fs::path corpus = test::sharedDir().empty() ? fs::path() : test::sharedDir() / "gltf-validator-corpus";
  if (corpus.empty() || !fs::is_directory(corpus)) GTEST_SKIP() << "no validator corpus";

  // Run every asset that has a report.
  std::vector<Outcome> outcomes;
  for (const auto& entry : fs::recursive_directory_iterator(corpus)) {
    const std::string reportName = entry.path().filename().string();
    const std::string suffix = ".report.json";
    if (reportName.size() <= suffix.size() ||
        reportName.compare(reportName.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const fs::path asset = entry.path().parent_path() / reportName.substr(0, reportName.size() - suffix.size());
    const json report = json::parse(std::ifstream(entry.path()));

    Outcome outcome;
    outcome.asset = fs::relative(asset, corpus).string();
    outcome.numErrors = report["issues"]["numErrors"].get<int>();
    outcome.reportTriangles = report.value(json::json_pointer("/info/totalTriangleCount"), size_t(0));
    if (const std::optional<json> doc = assetJson(asset)) outcome.displaysTriangles = displaysTriangles(*doc);
    try {
      const Scene scene = loadGltf(asset);
      outcome.loaded = true;
      outcome.triangles = scene.triangleCount();
    } catch (const InputError& e) {
      outcome.message = e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << outcome.asset << ": threw a non-InputError: " << e.what();
    }
    outcomes.push_back(outcome);
  }
  std::sort(outcomes.begin(), outcomes.end(), [](const Outcome& a, const Outcome& b) { return a.asset < b.asset; });
  ASSERT_GT(outcomes.size(), 300u);

  // Check the valid assets; count everything for the summary.
  int invalidRefused = 0, invalidLoaded = 0, validLoaded = 0, validNothingToDraw = 0, validRefusedOnPurpose = 0;
  std::vector<const Outcome*> invalidButLoaded;
  for (const Outcome& o : outcomes) {
    if (o.numErrors > 0) {
      (o.loaded ? invalidLoaded : invalidRefused)++;
      if (o.loaded) invalidButLoaded.push_back(&o);
      EXPECT_EQ(o.loaded, kKnowinglyAccepted.count(o.asset) == 1)
          << o.asset << (o.loaded ? " is invalid and loaded but is not in kKnowinglyAccepted"
                                  : " is in kKnowinglyAccepted but was refused: " + o.message);
      continue;
    }
    auto expected = kExpectedRefusals.find(o.asset);
    if (expected != kExpectedRefusals.end()) {
      ++validRefusedOnPurpose;
      EXPECT_FALSE(o.loaded) << o.asset << " is in kExpectedRefusals but loaded";
      EXPECT_NE(o.message.find(expected->second.messagePart), std::string::npos) << o.asset << ": " << o.message;
    } else if (o.displaysTriangles) {
      ++validLoaded;
      EXPECT_TRUE(o.loaded) << o.asset << " is valid but was refused: " << o.message;
    } else {
      ++validNothingToDraw;
      EXPECT_FALSE(o.loaded) << o.asset << " has nothing to draw but loaded";
    }
  }

  // Summary.
  std::cout << "\nglTF-Validator corpus: " << outcomes.size() << " assets\n"
            << "  invalid (numErrors > 0):   " << invalidRefused << " refused, " << invalidLoaded << " loaded\n"
            << "  valid, scene has triangles: " << validLoaded << " (must load)\n"
            << "  valid, refused on purpose:  " << validRefusedOnPurpose << " (kExpectedRefusals)\n"
            << "  valid, nothing to draw:     " << validNothingToDraw << " (must be refused)\n";
  for (const auto& [asset, why] : kExpectedRefusals)
    std::cout << "    refused on purpose: " << asset << ": " << why.reason << "\n";
  std::cout << "  loaded valid assets (triangles as drawn / validator's count over meshes):\n";
  for (const Outcome& o : outcomes)
    if (o.numErrors == 0 && o.loaded)
      std::cout << "    " << o.asset << ": " << o.triangles << " / " << o.reportTriangles << "\n";
  std::cout << "  invalid assets knowingly loaded (kKnowinglyAccepted):\n";
  for (const Outcome* o : invalidButLoaded)
    std::cout << "    " << o->asset << " (" << o->numErrors << " errors, " << o->triangles
              << " triangles): "
              << (kKnowinglyAccepted.count(o->asset) ? kKnowinglyAccepted.at(o->asset) : "NOT LISTED") << "\n";
}

}  // namespace
}  // namespace sl
