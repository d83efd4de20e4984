// libFuzzer target: the glTF loader on arbitrary bytes, as .glb and as .gltf.
// Contract (issue 4): any input either loads into a scene of finite
// positions with in-range indices, or throws sl::InputError. Anything else,
// a crash, a sanitizer report, another exception, is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"

namespace {

// One folder per process, so parallel fuzzing jobs do not collide; the file
// name's extension chooses the parser.
const std::filesystem::path& workFolder() {
  static const std::filesystem::path folder = [] {
    auto f = std::filesystem::temp_directory_path() / ("shadowlab-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

void checkScene(const sl::Scene& scene) {
  for (const sl::MeshInstance& mesh : scene.meshes) {
    for (const glm::vec3& p : mesh.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (const uint32_t i : mesh.indices)
      if (i >= mesh.positions.size()) std::abort();
    if (mesh.normals.size() != mesh.positions.size()) std::abort();
  }
}

void loadAs(const uint8_t* data, size_t size, const char* name) {
  const std::filesystem::path file = workFolder() / name;
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    checkScene(sl::loadGltf(file));
  } catch (const sl::InputError&) {
    // The expected answer to bad input.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The first byte picks the container, so one corpus serves both parsers.
  if (size == 0) return 0;
  loadAs(data + 1, size - 1, (data[0] & 1) ? "input.glb" : "input.gltf");
  return 0;
}
