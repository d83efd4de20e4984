// Test helpers: temporary folders and small glTF files built in code.
//
// GltfBuilder writes the JSON with nlohmann::json and packs binary data into
// one buffer, so each malformed-input test starts from a valid file and
// changes exactly one thing.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sl::test {

namespace fs = std::filesystem;

/// The folder of shared test data, or empty when it is absent.
fs::path sharedDir();

/// A fresh folder under the system temp folder, removed with its contents.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& bytes) const;
  fs::path write(const std::string& name, const std::vector<uint8_t>& bytes) const;

 private:
  fs::path path_;
};

std::vector<uint8_t> readBytes(const fs::path& file);
std::string base64(const std::vector<uint8_t>& bytes);

class GltfBuilder {
 public:
  GltfBuilder();

  nlohmann::json& json() { return doc_; }
  std::vector<uint8_t>& bin() { return bin_; }

  /// Appends bytes (4-byte aligned) and a bufferView over them; stride 0 = none.
  int bufferView(const void* bytes, size_t size, int byteStride = 0);
  int accessor(int bufferView, int componentType, size_t count, const std::string& type, size_t byteOffset = 0);
  int positions(const std::vector<glm::vec3>& values);  ///< with min/max, as §3.7.2.1 requires
  int normals(const std::vector<glm::vec3>& values);
  int texcoords(const std::vector<glm::vec2>& values);
  int indices(const std::vector<uint16_t>& values);
  int mesh(const nlohmann::json& primitive);  ///< one-primitive mesh
  int node(const nlohmann::json& node);
  void scene(const std::vector<int>& roots);

  /// name.gltf, plus name.bin unless the buffer URI was set by the test
  /// (json()["buffers"][0]["uri"]), in which case no .bin is written.
  fs::path writeGltf(const fs::path& dir, const std::string& name) const;
  /// The same asset as one .glb (JSON chunk + BIN chunk, glTF 2.0 §4).
  std::vector<uint8_t> glb() const;
  fs::path writeGlb(const fs::path& dir, const std::string& name) const;

 private:
  nlohmann::json doc_;
  std::vector<uint8_t> bin_;
};

/// A 2 x 2 quad at y = 0 facing +Y (4 vertices, normals, u16 indices, 2
/// triangles) on node 0 "quad" of scene 0.
GltfBuilder quadAsset();

/// A closed unit cube (24 vertices, outward normals, CCW from outside,
/// 12 triangles) on a node with the given extra properties (e.g. "scale").
GltfBuilder cubeAsset(const nlohmann::json& nodeProperties = nlohmann::json::object(), bool withNormals = true);

}  // namespace sl::test
