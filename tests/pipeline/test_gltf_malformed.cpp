// Malformed, hostile and unsupported glTF inputs: each must be refused with
// an InputError whose message names the file and the problem, never crash.
#include "gltf_fixture.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"
#include "pipeline/image_io.h"

#include <gtest/gtest.h>

#include <cstring>

namespace sl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::GltfBuilder;
using test::TempDir;

// Loads `file` expecting an InputError that names the file and contains `problem`.
void expectRefused(const fs::path& file, const std::string& problem) {
  try {
    loadGltf(file);
    ADD_FAILURE() << file << ": loaded, expected an error containing '" << problem << "'";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << "expected '" << problem << "' in: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  }
}

void expectRefused(const GltfBuilder& asset, const std::string& problem) {
  TempDir dir;
  expectRefused(asset.writeGltf(dir.path(), "bad"), problem);
}

// ---- File level ----------------------------------------------------------------

TEST(GltfMalformed, ZeroByteFile) {
  TempDir dir;
  expectRefused(dir.write("empty.glb", std::string()), "is empty (0 bytes)");
  expectRefused(dir.write("empty.gltf", std::string()), "is empty (0 bytes)");
}

TEST(GltfMalformed, MissingFile) {
  TempDir dir;
  expectRefused(dir.path() / "nothing.gltf", "is not a readable file");
}

TEST(GltfMalformed, FileOverOneGibibyte) {
  TempDir dir;
  const fs::path file = dir.write("huge.glb", std::string("glTF"));
  fs::resize_file(file, (std::uintmax_t{1} << 30) + 1);  // sparse: no disk space used
  expectRefused(file, "larger than 1 GiB");
}

TEST(GltfMalformed, WrongGlbMagic) {
  TempDir dir;
  std::vector<uint8_t> glb = test::quadAsset().glb();
  std::memcpy(glb.data(), "glTX", 4);
  expectRefused(dir.write("magic.glb", glb), "Invalid magic");
}

TEST(GltfMalformed, TruncatedGlb) {
  TempDir dir;
  const std::vector<uint8_t> glb = test::quadAsset().glb();
  for (size_t keep : {size_t(7), size_t(19), glb.size() / 2, glb.size() - 4})
    expectRefused(dir.write("cut.glb", std::vector<uint8_t>(glb.begin(), glb.begin() + long(keep))),
                  "not a valid glTF binary (GLB) file");
}

TEST(GltfMalformed, JsonSyntaxError) {
  TempDir dir;
  expectRefused(dir.write("syntax.gltf", std::string(R"({"asset": {"version": "2.0"}, "nodes": [)")),
                "not a valid glTF JSON file");
}

TEST(GltfMalformed, UnsupportedMajorVersion) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["asset"]["version"] = "3.0";
  expectRefused(asset, "glTF version '3.0' is not supported");
}

// ---- Accessors and indices ------------------------------------------------------------

TEST(GltfMalformed, AccessorOutOfBoundsOfItsBufferView) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["accessors"][0]["count"] = 5;  // the view holds 4 positions
  expectRefused(asset, "runs past the end of bufferView");
  asset = test::quadAsset();
  asset.json()["accessors"][0]["byteOffset"] = 4;
  expectRefused(asset, "runs past the end of bufferView");
}

TEST(GltfMalformed, BufferViewOutOfBoundsOfItsBuffer) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["bufferViews"][0]["byteOffset"] = 1000;
  expectRefused(asset, "runs past the end of buffer");
}

TEST(GltfMalformed, HugeCountsDoNotOverflow) {
  for (std::uint64_t count : {std::uint64_t{1} << 40, ~std::uint64_t{0} / 12 + 2}) {
    GltfBuilder asset = test::quadAsset();
    asset.json()["accessors"][0]["count"] = count;
    expectRefused(asset, "accessor 0");
  }
  GltfBuilder asset = test::quadAsset();
  asset.json()["accessors"][0]["byteOffset"] = ~std::uint64_t{0} - 3;
  expectRefused(asset, "accessor 0");
}

TEST(GltfMalformed, IndexBeyondVertexCount) {
  GltfBuilder asset = test::quadAsset();
  const std::vector<uint16_t> indices = {0, 1, 7, 0, 2, 3};
  std::memcpy(asset.bin().data() + asset.json()["bufferViews"][2]["byteOffset"].get<size_t>(), indices.data(), 12);
  expectRefused(asset, "index 7 is beyond the vertex count 4");
}

TEST(GltfMalformed, WrongComponentAndElementTypes) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["accessors"][0]["type"] = "VEC2";
  expectRefused(asset, "used as POSITION has the wrong type");
  asset = test::quadAsset();
  asset.json()["accessors"][2]["componentType"] = 5126;  // float indices
  expectRefused(asset, "used as indices has a component type");
}

TEST(GltfMalformed, StrideSmallerThanElement) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["bufferViews"][0]["byteStride"] = 8;
  expectRefused(asset, "smaller than the element");
}

TEST(GltfMalformed, AttributeCountsDiffer) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["accessors"][1]["count"] = 3;
  expectRefused(asset, "NORMAL has 3 elements but POSITION has 4");
}

TEST(GltfMalformed, SparseIndicesOutOfRange) {
  GltfBuilder asset = test::quadAsset();
  const uint16_t index = 9;
  const glm::vec3 value(0.0f);
  const int indexView = asset.bufferView(&index, sizeof index);
  const int valueView = asset.bufferView(&value, sizeof value);
  asset.json()["accessors"][0]["sparse"] = {{"count", 1},
                                            {"indices", {{"bufferView", indexView}, {"componentType", 5123}}},
                                            {"values", {{"bufferView", valueView}}}};
  expectRefused(asset, "sparse index 9 is out of range");
}

// ---- URIs -----------------------------------------------------------------------------

TEST(GltfMalformed, UriWithDotDot) {
  TempDir dir;
  GltfBuilder asset = test::quadAsset();
  asset.writeGltf(dir.path(), "real");  // real.bin exists, reachable as ../<dir>/real.bin
  asset.json()["buffers"][0]["uri"] = "../" + dir.path().filename().string() + "/real.bin";
  expectRefused(asset.writeGltf(dir.path(), "bad"), "paths containing '..' are not allowed");
}

TEST(GltfMalformed, AbsoluteUri) {
  TempDir dir;
  GltfBuilder asset = test::quadAsset();
  asset.writeGltf(dir.path(), "real");
  asset.json()["buffers"][0]["uri"] = (dir.path() / "real.bin").string();  // exists
  expectRefused(asset.writeGltf(dir.path(), "bad"), "absolute paths are not allowed");
}

TEST(GltfMalformed, TildeUri) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["buffers"][0]["uri"] = "~/x.bin";
  expectRefused(asset, "starting with '~'");
}

TEST(GltfMalformed, SchemeUri) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["buffers"][0]["uri"] = "file:///etc/passwd";
  expectRefused(asset, "File not found : file:///etc/passwd");  // never looked up as a path
}

// tinygltf once passed URIs to wordexp(), which runs $(...) (CVE-2022-3008).
TEST(GltfMalformed, ShellCommandInUriIsNeverRun) {
  // The canary lives in the test's own temporary folder: if any expansion
  // ran the command, the file would appear there.
  TempDir dir;
  const fs::path canary = dir.path() / "pwned";
  GltfBuilder asset = test::quadAsset();
  asset.json()["buffers"][0]["uri"] = "$(touch " + canary.string() + ").bin";
  EXPECT_THROW(loadGltf(asset.writeGltf(dir.path(), "shell")), InputError);
  asset.json()["buffers"][0]["uri"] = "`touch " + canary.string() + "`.bin";
  EXPECT_THROW(loadGltf(asset.writeGltf(dir.path(), "shell")), InputError);
  EXPECT_FALSE(fs::exists(canary));
}

TEST(GltfMalformed, SymlinkOutOfTheAssetFolder) {
  TempDir outside, dir;
  GltfBuilder asset = test::quadAsset();
  asset.writeGltf(outside.path(), "real");
  fs::create_symlink(outside.path() / "real.bin", dir.path() / "link.bin");
  asset.json()["buffers"][0]["uri"] = "link.bin";
  expectRefused(asset.writeGltf(dir.path(), "bad"), "resolves outside the asset folder");
}

TEST(GltfMalformed, BadBase64DataUri) {
  for (const char* uri : {"data:application/octet-stream;base64,!!!!not*base64",
                          "data:application/octet-stream;base64,", "data:application/octet-stream;base64,AAAA"}) {
    GltfBuilder asset = test::quadAsset();
    asset.json()["buffers"][0]["uri"] = uri;
    expectRefused(asset, "not a valid glTF JSON file");
  }
}

TEST(GltfMalformed, MissingBufferFile) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["buffers"][0]["uri"] = "absent.bin";
  expectRefused(asset, "absent.bin");
}

// ---- Node graph ------------------------------------------------------------------------

TEST(GltfMalformed, CyclicNodeGraph) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["nodes"][0]["children"] = {1};
  asset.node({{"children", {0}}});
  expectRefused(asset, "node graph has a cycle at node");
  asset = test::quadAsset();
  asset.json()["nodes"][0]["children"] = {0};
  expectRefused(asset, "node graph has a cycle at node 0");
}

TEST(GltfMalformed, NodeWithTwoParents) {
  GltfBuilder asset = test::quadAsset();
  asset.node({{"children", {0}}});
  asset.node({{"children", {0}}});
  asset.scene({1, 2});
  expectRefused(asset, "node 0 is a child of both node 1 and node 2");
}

TEST(GltfMalformed, DeepHierarchyIsRefusedWithoutRecursion) {
  GltfBuilder asset = test::quadAsset();
  // A chain of 20000 nodes: too deep, and deep enough to strain the stack of
  // a recursive traversal (the loader has none: gltf_nodes.h).
  const int chain = 20000;
  for (int i = 1; i <= chain; ++i) asset.node(i < chain ? json{{"children", {i + 1}}} : json{{"children", {0}}});
  asset.scene({1});
  expectRefused(asset, "deeper than 1024 levels");
}

TEST(GltfMalformed, ChildIndexOutOfRange) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["nodes"][0]["children"] = {42};
  expectRefused(asset, "node 42 does not exist");
}

TEST(GltfMalformed, SceneListsANonRootNode) {
  GltfBuilder asset = test::quadAsset();
  asset.node({{"children", {0}}});
  asset.scene({1, 0});
  expectRefused(asset, "not a root node");
}

// ---- Content ---------------------------------------------------------------------------

TEST(GltfMalformed, NoTriangles) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["meshes"][0]["primitives"][0]["mode"] = 0;  // POINTS
  expectRefused(asset, "no triangles to draw");
  asset = test::quadAsset();
  asset.json()["nodes"][0].erase("mesh");
  expectRefused(asset, "no triangles to draw");
}

TEST(GltfMalformed, UnsupportedRequiredExtensions) {
  for (const char* name :
       {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_mesh_quantization", "KHR_texture_transform"}) {
    GltfBuilder asset = test::quadAsset();
    asset.json()["extensionsUsed"] = {name};
    asset.json()["extensionsRequired"] = {name};
    expectRefused(asset, std::string("requires extension ") + name);
  }
}

TEST(GltfMalformed, MaterialIndexOutOfRange) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["meshes"][0]["primitives"][0]["material"] = 3;
  expectRefused(asset, "material 3 does not exist");
}

// ---- Images ----------------------------------------------------------------------------

GltfBuilder texturedQuad(const std::vector<uint8_t>& image) {
  GltfBuilder asset = test::quadAsset();
  asset.json()["images"] = {{{"uri", "data:image/png;base64," + test::base64(image)}}};
  asset.json()["textures"] = {{{"source", 0}}};
  asset.json()["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  asset.json()["meshes"][0]["primitives"][0]["material"] = 0;
  return asset;
}

std::vector<uint8_t> pngHeader(uint32_t width, uint32_t height) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) png.push_back(uint8_t(v >> shift));
  png.insert(png.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});  // depth, RGBA, methods, CRC (wrong, unread)
  return png;
}

TEST(GltfMalformed, ImageOverPixelLimitIsRefusedBeforeDecoding) {
  expectRefused(texturedQuad(pngHeader(20000, 20000)), "more than the limit of 64 Mi pixels");
}

TEST(GltfMalformed, TextureThatDoesNotDecode) {
  expectRefused(texturedQuad(pngHeader(4, 4)), "image 0 does not decode");
  expectRefused(texturedQuad({'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0}), "not a PNG or JPEG image");
}

TEST(GltfMalformed, ImageBufferViewOutOfBounds) {
  // tinygltf 2.7 hands such bytes to the image loader unchecked; we must not read them.
  GltfBuilder asset = texturedQuad({});
  asset.json()["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
  asset.json()["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 1 << 20}, {"byteLength", 1 << 20}});
  asset.json()["images"][0]["bufferView"] = asset.json()["bufferViews"].size() - 1;
  expectRefused(asset, "runs past the end of buffer");
}

}  // namespace
}  // namespace sl
