#include "pipeline/gltf_loader.h"

#include "pipeline/errors.h"
#include "pipeline/gltf_common.h"
#include "pipeline/gltf_fs.h"
#include "pipeline/gltf_images.h"
#include "pipeline/gltf_mesh.h"
#include "pipeline/gltf_nodes.h"
#include "pipeline/gltf_objects.h"
#include "pipeline/limits.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>

namespace sl {

namespace fs = std::filesystem;
using namespace gltf;

namespace {

// ---- Parsing -------------------------------------------------------------------

// GLB by extension, else by its magic "glTF" (glTF 2.0 §4, GLB file format).
bool isBinary(const fs::path& file, const std::vector<unsigned char>& bytes) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (extension == ".glb") return true;
  if (extension == ".gltf") return false;
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// tinygltf's messages span lines; ours are one line.
std::string oneLine(const std::string& text) {
  std::string line;
  for (char c : text) line += (c == '\n' || c == '\r') ? std::string("; ") : std::string(1, c);
  while (!line.empty() && (line.back() == ' ' || line.back() == ';')) line.pop_back();
  return line.empty() ? "no details given" : line;
}

// The JSON text of the file: the whole .gltf, or a GLB's first chunk (glTF
// 2.0 §4.4: 12-byte header, then chunk length, chunk type, chunk data).
std::string_view jsonText(const std::vector<unsigned char>& bytes, bool binary) {
  const char* data = reinterpret_cast<const char*>(bytes.data());
  if (!binary) return {data, bytes.size()};
  if (bytes.size() < 20) return {};
  uint32_t length = 0;
  std::memcpy(&length, data + 12, 4);
  return {data + 20, std::min<size_t>(length, bytes.size() - 20)};
}

// Refuses JSON nested deeper than the limit before any parser recurses
// through it. Brackets inside strings (with their escapes) do not count.
void checkJsonDepth(std::string_view json) {
  int depth = 0;
  bool inString = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits::kMaxJsonDepth) fail("JSON is nested deeper than {} levels", limits::kMaxJsonDepth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

tinygltf::Model parse(const fs::path& file, DeferredImages& images, std::vector<std::string>& log) {
  // Size limits before anything is parsed.
  const std::vector<unsigned char> bytes = readWholeFileLimited(file);
  const bool binary = isBinary(file, bytes);
  checkJsonDepth(jsonText(bytes, binary));

  // tinygltf with our file access and deferred image decoding.
  AssetFolder folder = makeAssetFolder(file);
  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks(safeFsCallbacks(folder));
  parser.SetImageLoader(&deferImage, &images);
  tinygltf::Model model;
  std::string err, warn;
  const unsigned size = unsigned(bytes.size());  // <= 1 GiB, checked above
  const bool ok = binary ? parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, folder.baseDir)
                         : parser.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                      size, folder.baseDir);

  // A refused URI is an error even where tinygltf only warned (images).
  if (!folder.refusal.empty()) fail("{}", folder.refusal);
  if (!ok) fail("not a valid glTF {} file: {}", binary ? "binary (GLB)" : "JSON", oneLine(err));
  if (!err.empty()) log.push_back("tinygltf: " + oneLine(err));
  if (!warn.empty()) log.push_back("tinygltf: " + oneLine(warn));
  return model;
}

// ---- Version and extensions (glTF 2.0 §3.2, §3.12) -------------------------------

bool isSupportedExtension(const std::string& name) {
  return name == "KHR_lights_punctual" || name.rfind("KHR_materials_", 0) == 0;
}

void checkVersionAndExtensions(const tinygltf::Model& model, std::vector<std::string>& log) {
  // Minor versions are forward compatible (§2.5); other majors are not.
  const std::string& version = model.asset.version;
  if (version.rfind("2.", 0) != 0) fail("glTF version '{}' is not supported (2.x only)", version);
  const std::string& minVersion = model.asset.minVersion;
  if (!minVersion.empty() && minVersion != "2.0") fail("asset requires glTF {} (2.0 supported)", minVersion);

  for (const std::string& name : model.extensionsRequired)
    if (!isSupportedExtension(name)) fail("requires extension {}, which is not supported", name);
  std::string ignored;
  for (const std::string& name : model.extensionsUsed)
    if (!isSupportedExtension(name)) ignored += (ignored.empty() ? "" : ", ") + name;
  if (!ignored.empty()) log.push_back("extensions used but ignored: " + ignored);
}

// ---- Log of what was skipped or computed -------------------------------------------

void logStats(const PrimitiveStats& s, std::vector<std::string>& log) {
  auto note = [&](size_t count, const char* text) {
    if (count > 0) log.push_back(fmt::format(fmt::runtime(text), count));
  };
  note(s.pointAndLinePrimitives, "skipped {} POINTS/LINES primitives: only triangles are drawn");
  note(s.primitivesWithoutPosition, "skipped {} primitives without POSITION");
  note(s.nonFiniteTriangles, "skipped {} triangles with non-finite positions");
  note(s.repairedNormals, "replaced {} non-finite or zero normals by +Y");
  note(s.flatShadedPrimitives, "computed flat normals for {} primitives without NORMAL (glTF 2.0 §3.7.2.1)");
  note(s.skinnedInstances, "drew {} skinned mesh instances unskinned, in bind pose");
  note(s.zeroFilledAttributes, "read {} attribute accessors without bufferView or sparse data as zeros");
  note(s.morphedPrimitives, "ignored morph targets of {} primitives (drawn with zero weights)");
}

// ---- Loading -------------------------------------------------------------------------

Scene loadOrFail(const fs::path& file) {
  Scene scene;
  DeferredImages images;
  const tinygltf::Model model = parse(file, images, scene.log);
  checkVersionAndExtensions(model, scene.log);
  const std::vector<PlacedNode> nodes = placeSceneNodes(model, scene.log);
  scene.materials = convertMaterials(model, images, scene.textures, scene.log);

  // One instance per (node, primitive); cameras and lights where nodes carry them.
  PrimitiveStats stats;
  uint64_t triangles = 0;
  for (const PlacedNode& node : nodes) {
    const int meshIndex = model.nodes[size_t(node.index)].mesh;
    if (meshIndex >= 0) {
      const tinygltf::Mesh& mesh = at(model.meshes, meshIndex, "mesh");
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        std::optional<MeshInstance> instance = buildInstance(model, node, meshIndex, int(p), stats);
        if (!instance || instance->triangleCount() == 0) continue;
        triangles += instance->triangleCount();
        if (triangles > limits::kMaxSceneTriangles)
          fail("scene has more than {} triangles as drawn", limits::kMaxSceneTriangles);
        scene.meshes.push_back(std::move(*instance));
      }
    }
    if (std::optional<Camera> camera = cameraOf(model, node, scene.log)) scene.cameras.push_back(*camera);
    if (std::optional<Light> light = lightOf(model, node, scene.log)) scene.lights.push_back(*light);
  }
  logStats(stats, scene.log);

  scene.updateBounds();
  if (scene.triangleCount() == 0) fail("no triangles to draw");
  return scene;
}

}  // namespace

Scene loadGltf(const fs::path& file) {
  // Every failure leaves as one InputError naming the file.
  try {
    return loadOrFail(file);
  } catch (const FormatError& e) {
    throw InputError(fmt::format("{}: {}", file.string(), e.what()));
  } catch (const std::bad_alloc&) {
    throw InputError(fmt::format("{}: out of memory while loading", file.string()));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: {}", file.string(), e.what()));
  }
}

}  // namespace sl
