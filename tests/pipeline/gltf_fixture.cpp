#include "gltf_fixture.h"

#include <unistd.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace sl::test {

fs::path sharedDir() {
  const fs::path dir(SHADOWLAB_SHARED_DIR);
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

// ---- TempDir --------------------------------------------------------------------

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ =
      fs::temp_directory_path() / ("shadowlab-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path TempDir::write(const std::string& name, const std::string& bytes) const {
  const fs::path file = path_ / name;
  std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return file;
}

fs::path TempDir::write(const std::string& name, const std::vector<uint8_t>& bytes) const {
  return write(name, std::string(bytes.begin(), bytes.end()));
}

std::vector<uint8_t> readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0,
                   b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t triple = b0 << 16 | b1 << 8 | b2;
    out += kAlphabet[triple >> 18 & 63];
    out += kAlphabet[triple >> 12 & 63];
    out += i + 1 < bytes.size() ? kAlphabet[triple >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

// ---- GltfBuilder ---------------------------------------------------------------------

GltfBuilder::GltfBuilder() {
  doc_ = {{"asset", {{"version", "2.0"}, {"generator", "shadowlab tests"}}},
          {"buffers", nlohmann::json::array({nlohmann::json::object()})},
          {"bufferViews", nlohmann::json::array()},
          {"accessors", nlohmann::json::array()},
          {"meshes", nlohmann::json::array()},
          {"nodes", nlohmann::json::array()}};
}

int GltfBuilder::bufferView(const void* bytes, size_t size, int byteStride) {
  while (bin_.size() % 4 != 0) bin_.push_back(0);
  nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
  if (byteStride != 0) view["byteStride"] = byteStride;
  const auto* p = static_cast<const uint8_t*>(bytes);
  bin_.insert(bin_.end(), p, p + size);
  doc_["bufferViews"].push_back(view);
  return int(doc_["bufferViews"].size() - 1);
}

int GltfBuilder::accessor(int bufferView, int componentType, size_t count, const std::string& type, size_t byteOffset) {
  doc_["accessors"].push_back({{"bufferView", bufferView},
                               {"byteOffset", byteOffset},
                               {"componentType", componentType},
                               {"count", count},
                               {"type", type}});
  return int(doc_["accessors"].size() - 1);
}

int GltfBuilder::positions(const std::vector<glm::vec3>& values) {
  const int view = bufferView(values.data(), values.size() * sizeof(glm::vec3));
  const int index = accessor(view, 5126, values.size(), "VEC3");
  glm::vec3 lo(values.empty() ? glm::vec3(0) : values[0]), hi = lo;
  for (const glm::vec3& v : values) lo = glm::min(lo, v), hi = glm::max(hi, v);
  doc_["accessors"][size_t(index)]["min"] = {lo.x, lo.y, lo.z};
  doc_["accessors"][size_t(index)]["max"] = {hi.x, hi.y, hi.z};
  return index;
}

int GltfBuilder::normals(const std::vector<glm::vec3>& values) {
  return accessor(bufferView(values.data(), values.size() * sizeof(glm::vec3)), 5126, values.size(), "VEC3");
}

int GltfBuilder::texcoords(const std::vector<glm::vec2>& values) {
  return accessor(bufferView(values.data(), values.size() * sizeof(glm::vec2)), 5126, values.size(), "VEC2");
}

int GltfBuilder::indices(const std::vector<uint16_t>& values) {
  return accessor(bufferView(values.data(), values.size() * sizeof(uint16_t)), 5123, values.size(), "SCALAR");
}

int GltfBuilder::mesh(const nlohmann::json& primitive) {
  doc_["meshes"].push_back({{"primitives", nlohmann::json::array({primitive})}});
  return int(doc_["meshes"].size() - 1);
}

int GltfBuilder::node(const nlohmann::json& node) {
  doc_["nodes"].push_back(node);
  return int(doc_["nodes"].size() - 1);
}

void GltfBuilder::scene(const std::vector<int>& roots) {
  doc_["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
  doc_["scene"] = 0;
}

fs::path GltfBuilder::writeGltf(const fs::path& dir, const std::string& name) const {
  nlohmann::json doc = doc_;
  nlohmann::json& buffer = doc["buffers"][0];
  if (!buffer.contains("byteLength")) buffer["byteLength"] = bin_.size();
  if (!buffer.contains("uri")) {
    buffer["uri"] = name + ".bin";
    std::ofstream(dir / (name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bin_.data()), std::streamsize(bin_.size()));
  }
  const fs::path file = dir / (name + ".gltf");
  std::ofstream(file) << doc.dump(1);
  return file;
}

std::vector<uint8_t> GltfBuilder::glb() const {
  nlohmann::json doc = doc_;
  doc["buffers"][0] = {{"byteLength", bin_.size()}};
  std::string json = doc.dump();
  while (json.size() % 4 != 0) json += ' ';  // glTF 2.0 §4: the JSON chunk is padded with spaces
  std::vector<uint8_t> bin = bin_;
  while (bin.size() % 4 != 0) bin.push_back(0);

  std::vector<uint8_t> out;
  auto put32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
  };
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  put32(2);
  put32(uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  put32(uint32_t(json.size()));
  put32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), json.begin(), json.end());
  put32(uint32_t(bin.size()));
  put32(0x004E4942);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

fs::path GltfBuilder::writeGlb(const fs::path& dir, const std::string& name) const {
  const fs::path file = dir / (name + ".glb");
  const std::vector<uint8_t> bytes = glb();
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return file;
}

// ---- Standard assets ---------------------------------------------------------------------

GltfBuilder quadAsset() {
  GltfBuilder b;
  // Seen from +Y: (-1,-1) (-1,1) (1,1) (1,-1) in (x, z) is counter-clockwise.
  const int position = b.positions({{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}});
  const int normal = b.normals({{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}});
  const int index = b.indices({0, 1, 2, 0, 2, 3});
  const int mesh = b.mesh({{"attributes", {{"POSITION", position}, {"NORMAL", normal}}}, {"indices", index}});
  b.node({{"name", "quad"}, {"mesh", mesh}});
  b.scene({0});
  return b;
}

GltfBuilder cubeAsset(const nlohmann::json& nodeProperties, bool withNormals) {
  std::vector<glm::vec3> positions, normals;
  std::vector<uint16_t> indices;
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.0f, -1.0f}) {
      glm::vec3 n(0.0f), u(0.0f);
      n[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      const glm::vec3 v = glm::cross(n, u);  // cross(u, v) = n: corners below are CCW from outside
      const uint16_t first = uint16_t(positions.size());
      for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        positions.push_back(0.5f * (n + c.x * u + c.y * v));
        normals.push_back(n);
      }
      indices.insert(indices.end(), {first, uint16_t(first + 1), uint16_t(first + 2), first, uint16_t(first + 2),
                                     uint16_t(first + 3)});
    }
  }
  GltfBuilder b;
  nlohmann::json attributes = {{"POSITION", b.positions(positions)}};
  if (withNormals) attributes["NORMAL"] = b.normals(normals);
  const int mesh = b.mesh({{"attributes", attributes}, {"indices", b.indices(indices)}});
  nlohmann::json node = nodeProperties;
  node["name"] = "cube";
  node["mesh"] = mesh;
  b.node(node);
  b.scene({0});
  return b;
}

}  // namespace sl::test
