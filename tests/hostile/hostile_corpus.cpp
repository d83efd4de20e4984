#include "hostile_corpus.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>

#include "../pipeline/gltf_fixture.h"

namespace sl::test {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void writeBytes(const fs::path& file, const std::vector<uint8_t>& bytes) {
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary).write(text.data(), std::streamsize(text.size()));
}

// One case: its name, what it expects, and how to write it into its folder
// (returning the file to load, relative to that folder).
struct Maker {
  std::string name;
  bool refused;
  std::string expect;
  std::function<std::string(const fs::path& folder)> write;
  std::string canary = {};
};

// A refused case made from an asset: written as <folder>/bad.gltf (+ .bin).
Maker refusedAsset(std::string name, std::string expect, std::function<void(GltfBuilder&)> change) {
  return {std::move(name), true, std::move(expect), [change](const fs::path& folder) {
            GltfBuilder asset = quadAsset();
            change(asset);
            asset.writeGltf(folder, "bad");
            return std::string("bad.gltf");
          }};
}

GltfBuilder texturedQuad(const std::vector<uint8_t>& image) {
  GltfBuilder asset = quadAsset();
  asset.json()["images"] = {{{"uri", "data:image/png;base64," + base64(image)}}};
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

// ---- Geometry that must render ----------------------------------------------------

// A ground quad (10 x 10 at y = 0) and the triangles under test as a second
// mesh, with a camera above looking down at the origin (or `camera` given).
Maker renders(std::string name, std::string expectNote, std::vector<glm::vec3> triangles,
              json cameraNode = json(), json meshNodeProperties = json::object()) {
  return {std::move(name), false, std::move(expectNote),
          [triangles, cameraNode, meshNodeProperties](const fs::path& folder) {
            GltfBuilder asset = quadAsset();
            asset.json()["nodes"][0]["scale"] = {5, 1, 5};
            std::vector<uint16_t> indices(triangles.size());
            for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint16_t(i);
            // Positions without min/max: they may hold NaN, which JSON cannot.
            const int view = asset.bufferView(triangles.data(), triangles.size() * sizeof(glm::vec3));
            const int positions = asset.accessor(view, 5126, triangles.size(), "VEC3");
            const int indexAccessor = asset.indices(indices);
            asset.mesh({{"attributes", {{"POSITION", positions}}}, {"indices", indexAccessor}});
            json node = meshNodeProperties;
            node["mesh"] = int(asset.json()["meshes"].size()) - 1;
            std::vector<int> roots = {0, asset.node(node)};
            asset.json()["cameras"] = {
                {{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"znear", 0.05}, {"zfar", 100.0}}}}};
            json camera = cameraNode.is_null() ? json{{"translation", {0.0, 6.0, 6.0}},
                                                      {"rotation", {-0.3826834, 0.0, 0.0, 0.9238795}}}
                                               : cameraNode;
            camera["camera"] = 0;
            roots.push_back(asset.node(camera));
            asset.scene(roots);
            asset.writeGltf(folder, "scene");
            return std::string("scene.gltf");
          }};
}

std::vector<Maker> makers() {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const float huge = 3.0e38f;
  std::vector<Maker> all;

  // ---- Files -------------------------------------------------------------------
  all.push_back({"zero-byte-glb", true, "is empty (0 bytes)", [](const fs::path& f) {
                   writeText(f / "empty.glb", "");
                   return std::string("empty.glb");
                 }});
  all.push_back({"zero-byte-gltf", true, "is empty (0 bytes)", [](const fs::path& f) {
                   writeText(f / "empty.gltf", "");
                   return std::string("empty.gltf");
                 }});
  all.push_back({"missing-file", true, "is not a readable file", [](const fs::path&) {
                   return std::string("nothing.gltf");
                 }});
  all.push_back({"directory-named-gltf", true, "is not a readable file", [](const fs::path& f) {
                   fs::create_directories(f / "folder.gltf");
                   return std::string("folder.gltf");
                 }});
  all.push_back({"over-one-gibibyte", true, "larger than 1 GiB", [](const fs::path& f) {
                   writeText(f / "huge.glb", "glTF");
                   fs::resize_file(f / "huge.glb", (std::uintmax_t{1} << 30) + 1);  // sparse: no disk used
                   return std::string("huge.glb");
                 }});
  all.push_back({"wrong-glb-magic", true, "Invalid magic", [](const fs::path& f) {
                   std::vector<uint8_t> glb = quadAsset().glb();
                   std::memcpy(glb.data(), "glTX", 4);
                   writeBytes(f / "magic.glb", glb);
                   return std::string("magic.glb");
                 }});
  for (int cut = 0; cut < 4; ++cut) {
    all.push_back({"truncated-glb-" + std::to_string(cut), true, "not a valid glTF binary (GLB) file",
                   [cut](const fs::path& f) {
                     const std::vector<uint8_t> glb = quadAsset().glb();
                     const size_t keep[] = {7, 19, glb.size() / 2, glb.size() - 4};
                     writeBytes(f / "cut.glb", std::vector<uint8_t>(glb.begin(), glb.begin() + long(keep[cut])));
                     return std::string("cut.glb");
                   }});
  }
  all.push_back({"json-syntax-error", true, "not a valid glTF JSON file", [](const fs::path& f) {
                   writeText(f / "syntax.gltf", R"({"asset": {"version": "2.0"}, "nodes": [)");
                   return std::string("syntax.gltf");
                 }});
  all.push_back({"json-nested-too-deep", true, "nested deeper than", [](const fs::path& f) {
                   // tinygltf's parser recurses per level: 20,000 levels of
                   // `extras` overflowed its stack before the depth limit.
                   writeText(f / "deep.gltf", R"({"asset": {"version": "2.0"}, "extras": )" +
                                                  std::string(20000, '[') + std::string(20000, ']') + "}");
                   return std::string("deep.gltf");
                 }});
  all.push_back(refusedAsset("major-version-3", "glTF version '3.0' is not supported",
                             [](GltfBuilder& a) { a.json()["asset"]["version"] = "3.0"; }));
  all.push_back(refusedAsset("missing-asset-field", "asset", [](GltfBuilder& a) { a.json().erase("asset"); }));

  // ---- Accessors, views, indices ------------------------------------------------
  all.push_back(refusedAsset("accessor-past-its-view", "runs past the end of bufferView",
                             [](GltfBuilder& a) { a.json()["accessors"][0]["count"] = 5; }));
  all.push_back(refusedAsset("accessor-offset-past-its-view", "runs past the end of bufferView",
                             [](GltfBuilder& a) { a.json()["accessors"][0]["byteOffset"] = 4; }));
  all.push_back(refusedAsset("view-past-its-buffer", "runs past the end of buffer",
                             [](GltfBuilder& a) { a.json()["bufferViews"][0]["byteOffset"] = 1000; }));
  all.push_back(refusedAsset("count-2-pow-40", "accessor 0",
                             [](GltfBuilder& a) { a.json()["accessors"][0]["count"] = std::uint64_t{1} << 40; }));
  all.push_back(refusedAsset("count-overflows-size", "accessor 0", [](GltfBuilder& a) {
    a.json()["accessors"][0]["count"] = ~std::uint64_t{0} / 12 + 2;  // count * 12 wraps around
  }));
  all.push_back(refusedAsset("offset-overflows-size", "accessor 0",
                             [](GltfBuilder& a) { a.json()["accessors"][0]["byteOffset"] = ~std::uint64_t{0} - 3; }));
  all.push_back(refusedAsset("index-beyond-vertex-count", "index 7 is beyond the vertex count 4", [](GltfBuilder& a) {
    const std::vector<uint16_t> indices = {0, 1, 7, 0, 2, 3};
    std::memcpy(a.bin().data() + a.json()["bufferViews"][2]["byteOffset"].get<size_t>(), indices.data(), 12);
  }));
  all.push_back(refusedAsset("position-of-type-vec2", "used as POSITION has the wrong type",
                             [](GltfBuilder& a) { a.json()["accessors"][0]["type"] = "VEC2"; }));
  all.push_back(refusedAsset("float-indices", "used as indices has a component type",
                             [](GltfBuilder& a) { a.json()["accessors"][2]["componentType"] = 5126; }));
  all.push_back(refusedAsset("stride-smaller-than-element", "smaller than the element",
                             [](GltfBuilder& a) { a.json()["bufferViews"][0]["byteStride"] = 8; }));
  all.push_back(refusedAsset("attribute-counts-differ", "NORMAL has 3 elements but POSITION has 4",
                             [](GltfBuilder& a) { a.json()["accessors"][1]["count"] = 3; }));
  all.push_back(refusedAsset("sparse-index-out-of-range", "sparse index 9 is out of range", [](GltfBuilder& a) {
    const uint16_t index = 9;
    const glm::vec3 value(0.0f);
    const int indexView = a.bufferView(&index, sizeof index);
    const int valueView = a.bufferView(&value, sizeof value);
    a.json()["accessors"][0]["sparse"] = {{"count", 1},
                                          {"indices", {{"bufferView", indexView}, {"componentType", 5123}}},
                                          {"values", {{"bufferView", valueView}}}};
  }));
  all.push_back(refusedAsset("missing-accessor", "indices accessor out of bounds",
                             [](GltfBuilder& a) { a.json()["meshes"][0]["primitives"][0]["indices"] = 9; }));
  all.push_back(refusedAsset("missing-buffer", "buffer 4",
                             [](GltfBuilder& a) { a.json()["bufferViews"][0]["buffer"] = 4; }));

  // ---- URIs: never outside the asset's folder, never expanded --------------------------
  all.push_back({"uri-with-dot-dot", true, "paths containing '..' are not allowed", [](const fs::path& f) {
                   GltfBuilder asset = quadAsset();
                   asset.writeGltf(f, "real");  // real.bin exists, reachable as ../<folder>/real.bin
                   asset.json()["buffers"][0]["uri"] = "../" + f.filename().string() + "/real.bin";
                   asset.writeGltf(f, "bad");
                   return std::string("bad.gltf");
                 }});
  all.push_back({"absolute-uri", true, "absolute paths are not allowed", [](const fs::path& f) {
                   GltfBuilder asset = quadAsset();
                   asset.writeGltf(f, "real");
                   asset.json()["buffers"][0]["uri"] = fs::absolute(f / "real.bin").string();  // exists
                   asset.writeGltf(f, "bad");
                   return std::string("bad.gltf");
                 }});
  all.push_back(refusedAsset("tilde-uri", "starting with '~'",
                             [](GltfBuilder& a) { a.json()["buffers"][0]["uri"] = "~/x.bin"; }));
  all.push_back(refusedAsset("file-scheme-uri", "File not found : file:///etc/passwd",
                             [](GltfBuilder& a) { a.json()["buffers"][0]["uri"] = "file:///etc/passwd"; }));
  // tinygltf once passed URIs to wordexp(), which runs $(...) (CVE-2022-3008):
  // if anything expanded them, the canary file would appear.
  for (const char* form : {"$(touch %s).bin", "`touch %s`.bin", "${HOME}/%s.bin"}) {
    const std::string name = std::string("shell-in-uri-") + (form[0] == '$' ? (form[1] == '(' ? "dollar" : "brace")
                                                                            : "backquote");
    all.push_back({name, true, "", [form](const fs::path& f) {
                     GltfBuilder asset = quadAsset();
                     std::string uri = form;
                     uri.replace(uri.find("%s"), 2, fs::absolute(f / "pwned").string());
                     asset.json()["buffers"][0]["uri"] = uri;
                     asset.writeGltf(f, "shell");
                     return std::string("shell.gltf");
                   },
                   name + "/pwned"});
  }
  all.push_back({"symlink-out-of-the-folder", true, "resolves outside the asset folder", [](const fs::path& f) {
                   fs::create_directories(f / "outside");
                   fs::create_directories(f / "asset");
                   GltfBuilder asset = quadAsset();
                   asset.writeGltf(f / "outside", "real");
                   fs::create_symlink(fs::absolute(f / "outside" / "real.bin"), f / "asset" / "link.bin");
                   asset.json()["buffers"][0]["uri"] = "link.bin";
                   asset.writeGltf(f / "asset", "bad");
                   return std::string("asset/bad.gltf");
                 }});
  all.push_back(refusedAsset("uri-is-a-folder", "", [](GltfBuilder& a) { a.json()["buffers"][0]["uri"] = "."; }));
  const char* badBase64[] = {"data:application/octet-stream;base64,!!!!not*base64",
                             "data:application/octet-stream;base64,", "data:application/octet-stream;base64,AAAA"};
  for (int i = 0; i < 3; ++i) {
    all.push_back(refusedAsset("bad-base64-" + std::to_string(i), "not a valid glTF JSON file",
                               [uri = std::string(badBase64[i])](GltfBuilder& a) { a.json()["buffers"][0]["uri"] = uri; }));
  }
  all.push_back(refusedAsset("missing-buffer-file", "absent.bin",
                             [](GltfBuilder& a) { a.json()["buffers"][0]["uri"] = "absent.bin"; }));

  // ---- Node graphs ---------------------------------------------------------------
  all.push_back(refusedAsset("two-node-cycle", "node graph has a cycle at node", [](GltfBuilder& a) {
    a.json()["nodes"][0]["children"] = {1};
    a.node({{"children", {0}}});
  }));
  all.push_back(refusedAsset("self-parent", "node graph has a cycle at node 0",
                             [](GltfBuilder& a) { a.json()["nodes"][0]["children"] = {0}; }));
  all.push_back(refusedAsset("node-with-two-parents", "node 0 is a child of both node 1 and node 2", [](GltfBuilder& a) {
    a.node({{"children", {0}}});
    a.node({{"children", {0}}});
    a.scene({1, 2});
  }));
  all.push_back(refusedAsset("hierarchy-20000-deep", "deeper than 1024 levels", [](GltfBuilder& a) {
    const int chain = 20000;
    for (int i = 1; i <= chain; ++i) a.node(i < chain ? json{{"children", {i + 1}}} : json{{"children", {0}}});
    a.scene({1});
  }));
  all.push_back(refusedAsset("child-index-out-of-range", "node 42 does not exist",
                             [](GltfBuilder& a) { a.json()["nodes"][0]["children"] = {42}; }));
  all.push_back(refusedAsset("scene-lists-a-child", "not a root node", [](GltfBuilder& a) {
    a.node({{"children", {0}}});
    a.scene({1, 0});
  }));

  // ---- Content ---------------------------------------------------------------------
  all.push_back(refusedAsset("points-only", "no triangles to draw",
                             [](GltfBuilder& a) { a.json()["meshes"][0]["primitives"][0]["mode"] = 0; }));
  all.push_back(refusedAsset("no-mesh", "no triangles to draw", [](GltfBuilder& a) { a.json()["nodes"][0].erase("mesh"); }));
  for (const char* extension :
       {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_mesh_quantization", "KHR_texture_transform"}) {
    all.push_back(refusedAsset(std::string("requires-") + extension, std::string("requires extension ") + extension,
                               [ext = std::string(extension)](GltfBuilder& a) {
                                 a.json()["extensionsUsed"] = {ext};
                                 a.json()["extensionsRequired"] = {ext};
                               }));
  }
  all.push_back(refusedAsset("material-out-of-range", "material 3 does not exist",
                             [](GltfBuilder& a) { a.json()["meshes"][0]["primitives"][0]["material"] = 3; }));
  // Finite as a double, infinite as a float: every vertex is skipped.
  all.push_back(refusedAsset("transform-beyond-float-range", "no triangles to draw", [](GltfBuilder& a) {
    a.json()["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    a.json()["nodes"][0]["matrix"][0] = 1e300;
  }));

  // ---- Images -------------------------------------------------------------------------
  auto imageCase = [&all](std::string name, std::string expect, std::vector<uint8_t> image) {
    all.push_back({std::move(name), true, std::move(expect), [image](const fs::path& f) {
                     texturedQuad(image).writeGltf(f, "bad");
                     return std::string("bad.gltf");
                   }});
  };
  imageCase("image-over-pixel-limit", "more than the limit of 64 Mi pixels", pngHeader(20000, 20000));
  imageCase("png-that-does-not-decode", "image 0 does not decode", pngHeader(4, 4));
  imageCase("gif-image", "not a PNG or JPEG image", {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0});
  all.push_back({"image-view-out-of-bounds", true, "runs past the end of buffer", [](const fs::path& f) {
                   // tinygltf 2.7 hands such bytes to the image loader unchecked.
                   GltfBuilder asset = texturedQuad({});
                   asset.json()["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 1 << 20}, {"byteLength", 1 << 20}});
                   asset.json()["images"] = {{{"bufferView", asset.json()["bufferViews"].size() - 1},
                                              {"mimeType", "image/png"}}};
                   asset.writeGltf(f, "bad");
                   return std::string("bad.gltf");
                 }});

  // ---- Geometry: rendered, never NaN, never a hang -------------------------------------
  const glm::vec3 a(-1, 1, 0), b(1, 1, 0), c(0, 2, 0);
  all.push_back(renders("nan-vertex", "skipped 1 triangles with non-finite positions",
                        {a, b, c, glm::vec3(nan, 1, 0), b, c}));
  all.push_back(renders("infinite-vertex", "skipped 2 triangles with non-finite positions",
                        {a, b, c, glm::vec3(inf, 1, 0), b, c, a, glm::vec3(0, -inf, 0), c}));
  all.push_back(renders("degenerate-triangles", "", {a, a, a, a, b, 0.5f * (a + b), a, b, c}));
  all.push_back(renders("sliver-triangles", "",
                        {glm::vec3(-4, 0.5f, 0), glm::vec3(4, 0.5f, 1e-6f), glm::vec3(4, 0.5f, 0), a, b, c,
                         glm::vec3(-3, 1, 0), glm::vec3(3, 1, 0), glm::vec3(3, 1.0000001f, 0)}));
  all.push_back(renders("near-float-limit", "",
                        {a, b, c, glm::vec3(-huge, 1, -huge), glm::vec3(huge, 1, -huge), glm::vec3(0, 1, huge)}));
  all.push_back(renders("overflow-after-transform", "skipped 1 triangles with non-finite positions",
                        {glm::vec3(-1e37f, 1, 0), glm::vec3(1e37f, 1, 0), glm::vec3(0, 2e37f, 0)}, json(),
                        json{{"scale", {1e3, 1e3, 1e3}}}));
  all.push_back(renders("denormal-coordinates", "",
                        {glm::vec3(0), glm::vec3(1e-42f, 0, 0), glm::vec3(0, 1e-42f, 1e-42f), a, b, c}));
  // The camera at (0, 1, 3) looking along -z: one triangle straddles the eye
  // (vertices behind it), one has a vertex on the eye's plane (w = 0), one
  // passes through the eye itself.
  const json eyeInside = {{"translation", {0.0, 1.0, 3.0}}};
  all.push_back(renders("vertices-behind-the-eye", "",
                        {glm::vec3(-2, 0.5f, 5), glm::vec3(2, 0.5f, 5), glm::vec3(0, 1.5f, -2), a, b, c}, eyeInside));
  all.push_back(renders("vertex-at-w-zero", "",
                        {glm::vec3(-1, 0.5f, 3), glm::vec3(1, 0.5f, 0), glm::vec3(0, 1.5f, 0),
                         glm::vec3(0, 1, 3), glm::vec3(1, 2, 3), glm::vec3(0, 2, 1)},
                        eyeInside));
  all.push_back(renders("triangle-through-the-eye", "",
                        {glm::vec3(-1, 1, 3), glm::vec3(1, 1, 3), glm::vec3(0, 1, 2), glm::vec3(0, 0.5f, 4),
                         glm::vec3(0, 1.5f, 4), glm::vec3(0, 1, 1)},
                        eyeInside));
  return all;
}

}  // namespace

std::vector<HostileCase> writeHostileCorpus(const fs::path& dir) {
  std::vector<HostileCase> cases;
  for (const Maker& maker : makers()) {
    const fs::path folder = dir / maker.name;
    fs::create_directories(folder);
    const std::string file = maker.write(folder);
    cases.push_back({maker.name, maker.name + "/" + file, maker.refused, maker.expect, maker.canary});
  }
  return cases;
}

}  // namespace sl::test
