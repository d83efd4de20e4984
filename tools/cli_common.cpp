#include "tools/cli_common.h"

#include <charconv>
#include <cmath>
#include <iostream>

#include "pipeline/default_scene.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"
#include "pipeline/scene_defaults.h"
#include "raster/conventions.h"

namespace sl::cli {

void printNote(const std::string& line) { std::cerr << "shadowlab: note: " << line << "\n"; }

namespace {

// "builtin:NAME" names a scene made in code (pipeline/default_scene.h); the
// prefix wins over a file of that name.
constexpr std::string_view kBuiltinPrefix = "builtin:";

bool isBuiltinScene(const std::string& scenePath) { return scenePath.starts_with(kBuiltinPrefix); }

// "default, open-meshes, ...".
std::string builtinSceneList() {
  std::string names;
  for (const std::string& known : builtinSceneNames()) names += (names.empty() ? "" : ", ") + known;
  return names;
}

Scene builtinScene(std::string_view name) {
  if (std::optional<Scene> scene = makeBuiltinScene(name)) return std::move(*scene);
  throw UsageError("unknown built-in scene '" + std::string(name) + "' (" + builtinSceneList() +
                   ", or boxes:N for a box field of about N triangles, N in [24, 16000000])");
}

}  // namespace

void addViewFlags(CLI::App& command, ViewFlags& flags) {
  command.add_option("scene", flags.scenePath,
                     "glTF 2.0 scene (.gltf or .glb), or builtin:NAME (" + builtinSceneList() +
                         "); default: the built-in default scene");
  command.add_option("--width", flags.width, "image width in pixels")->capture_default_str();
  command.add_option("--height", flags.height, "image height in pixels")->capture_default_str();
  command.add_option("--eye", flags.eye, "camera position X,Y,Z (world units)");
  command.add_option("--target", flags.target, "point the camera looks at X,Y,Z");
  command.add_option("--up", flags.up, "camera up vector X,Y,Z");
  command.add_option("--fov", flags.fovDegrees, "vertical field of view in degrees");
  command.add_option("--near", flags.nearPlane, "near plane distance (world units)");
  command.add_option("--far", flags.farPlane, "far plane distance (world units; inf for infinite)");
  command.add_option("--light", flags.lights,
                     "replace the scene's lights: point:X,Y,Z (position) or directional:X,Y,Z (direction of travel); repeatable")
      ->allow_extra_args(false);
  command.add_option("--threads", flags.threads, "worker threads; 0 = one per core")->capture_default_str();
}

namespace {

float parseFloat(std::string_view text, const std::string& flag) {
  // "inf" is accepted for --far.
  if (text == "inf") return std::numeric_limits<float>::infinity();
  float value = 0.0f;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || std::isnan(value)) {
    throw UsageError(flag + ": '" + std::string(text) + "' is not a number");
  }
  return value;
}

void checkSize(int value, const char* flag) {
  if (value < 1 || value > raster::kMaxFramebufferSide) {
    throw UsageError(std::string(flag) + " " + std::to_string(value) + " is outside [1, " +
                     std::to_string(raster::kMaxFramebufferSide) + "]");
  }
}

}  // namespace

glm::vec3 parseVec3(const std::string& text, const std::string& flag) {
  glm::vec3 v;
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = text.find(',', start);
    if ((i < 2) == (comma == std::string::npos)) throw UsageError(flag + ": '" + text + "' is not X,Y,Z");
    const std::string_view part = std::string_view(text).substr(start, i < 2 ? comma - start : std::string::npos);
    v[i] = parseFloat(part, flag);
    if (!std::isfinite(v[i])) throw UsageError(flag + ": '" + text + "' is not finite");
    start = comma + 1;
  }
  return v;
}

Light parseLight(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--light '" + text + "' is not point:X,Y,Z or directional:X,Y,Z");
  const std::string kind = text.substr(0, colon);
  const glm::vec3 v = parseVec3(text.substr(colon + 1), "--light");
  Light light;
  if (kind == "point") {
    light.type = Light::Type::Point;
    light.position = v;
    light.name = "cli point";
  } else if (kind == "directional") {
    if (glm::length(v) == 0.0f) throw UsageError("--light '" + text + "': direction is zero");
    light.type = Light::Type::Directional;
    light.direction = glm::normalize(v);
    light.name = "cli directional";
  } else {
    throw UsageError("--light: unknown light type '" + kind + "' (point or directional)");
  }
  return light;
}

std::vector<std::filesystem::path> sceneInputs(const ViewFlags& flags) {
  if (flags.scenePath.empty() || isBuiltinScene(flags.scenePath)) return {};
  return {flags.scenePath};
}

Scene loadScene(const ViewFlags& flags) {
  Scene scene = flags.scenePath.empty()              ? makeDefaultScene()
                : isBuiltinScene(flags.scenePath) ? builtinScene(std::string_view(flags.scenePath).substr(kBuiltinPrefix.size()))
                                                  : loadGltf(flags.scenePath);
  addDefaultViewAndLights(scene);
  return scene;
}

void printSceneNotes(const Scene& scene) {
  for (const std::string& line : scene.log) printNote(line);
}

FrameRequest makeRequest(const Scene& scene, const ViewFlags& flags) {
  checkSize(flags.width, "--width");
  checkSize(flags.height, "--height");
  FrameRequest request;
  request.scene = &scene;
  request.width = flags.width;
  request.height = flags.height;
  request.camera = scene.cameras.front();
  Camera& camera = request.camera;
  if (!flags.eye.empty()) {
    camera.eye = parseVec3(flags.eye, "--eye");
    camera.source = "cli";
    if (flags.target.empty()) camera.target = 0.5f * (scene.boundsMin + scene.boundsMax);
  }
  if (!flags.target.empty()) camera.target = parseVec3(flags.target, "--target");
  if (!flags.up.empty()) camera.up = parseVec3(flags.up, "--up");
  if (flags.fovDegrees) camera.fovYDegrees = *flags.fovDegrees;
  if (flags.nearPlane) camera.nearPlane = *flags.nearPlane;
  if (flags.farPlane) camera.farPlane = *flags.farPlane;
  if (!(camera.fovYDegrees > 0.0f && camera.fovYDegrees < 180.0f)) throw UsageError("--fov must be in (0, 180) degrees");
  if (!(camera.nearPlane > 0.0f) || !std::isfinite(camera.nearPlane)) throw UsageError("--near must be > 0");
  if (!(camera.farPlane > camera.nearPlane)) throw UsageError("--far must be greater than --near");
  if (glm::length(camera.target - camera.eye) == 0.0f) throw UsageError("--eye and --target are the same point");
  if (glm::length(glm::cross(camera.target - camera.eye, camera.up)) == 0.0f) {
    throw UsageError("--up is parallel to the view direction");
  }
  if (flags.lights.empty()) {
    request.lights = scene.lights;
  } else {
    for (const std::string& text : flags.lights) request.lights.push_back(parseLight(text));
  }
  return request;
}

void checkOutputPath(const std::filesystem::path& out, const std::vector<std::string>& extensions,
                     const std::vector<std::filesystem::path>& inputs, const std::string& what) {
  std::string extension = out.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  bool known = false;
  std::string list;
  for (const std::string& e : extensions) {
    known |= e == extension;
    list += (list.empty() ? "" : " or ") + e;
  }
  if (!known) throw UsageError(what + " '" + out.string() + "' must end in " + list);
  const std::filesystem::path folder = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(folder)) {
    throw UsageError(what + " '" + out.string() + "': folder '" + folder.string() + "' does not exist");
  }
  std::error_code ec;
  for (const auto& input : inputs) {
    if (std::filesystem::exists(out) && std::filesystem::equivalent(out, input, ec)) {
      throw UsageError(what + " '" + out.string() + "' is an input file; refusing to overwrite it");
    }
    if (std::filesystem::weakly_canonical(out, ec) == std::filesystem::weakly_canonical(input, ec)) {
      throw UsageError(what + " '" + out.string() + "' is also an input or another output");
    }
  }
}

void checkOutputFolder(const std::filesystem::path& folder, const std::string& flag) {
  std::error_code ec;
  if (folder.empty()) throw UsageError(flag + ": empty folder name");
  if (std::filesystem::exists(folder, ec)) {
    if (!std::filesystem::is_directory(folder, ec)) {
      throw UsageError(flag + " '" + folder.string() + "' exists and is not a folder");
    }
    return;
  }
  const std::filesystem::path parent = folder.has_parent_path() ? folder.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec)) {
    throw UsageError(flag + " '" + folder.string() + "': folder '" + parent.string() + "' does not exist");
  }
}

void makeOutputFolder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directory(folder, ec);
  if (ec && !std::filesystem::is_directory(folder)) {
    throw OutputError("cannot create " + folder.string() + ": " + ec.message());
  }
}

}  // namespace sl::cli
