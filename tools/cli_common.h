// What the subcommands share: scene loading, the camera and light flags, and
// the checks on output paths that run before anything is rendered.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "pipeline/scene.h"
#include "techniques/technique.h"

namespace sl::cli {

// A usage error: bad flag values, impossible sizes, unknown names. Exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The flags that choose what is seen and how it is lit.
struct ViewFlags {
  std::string scenePath;  // empty: the built-in default scene; "builtin:NAME": another built-in one
  int width = 1280, height = 720;
  std::string eye, target, up;  // "X,Y,Z"
  std::optional<float> fovDegrees, nearPlane, farPlane;
  std::vector<std::string> lights;  // "point:X,Y,Z" or "directional:X,Y,Z"
  int threads = 0;
};

void addViewFlags(CLI::App& command, ViewFlags& flags);

// Loads the scene (or builds the default one) and adds a default camera and
// lights where it has none. Its notes (scene.log) are printed by
// printSceneNotes once the command has succeeded, so that a failing command
// prints exactly one line.
Scene loadScene(const ViewFlags& flags);
// The input files of the view: the scene file, none for a built-in scene
// (for checkOutputPath's and checkOutputFolder's overwrite checks).
std::vector<std::filesystem::path> sceneInputs(const ViewFlags& flags);
void printSceneNotes(const Scene& scene);

// The request a technique renders: the scene's first camera unless flags
// override it, the scene's lights unless --light replaces them.
FrameRequest makeRequest(const Scene& scene, const ViewFlags& flags);

glm::vec3 parseVec3(const std::string& text, const std::string& flag);
Light parseLight(const std::string& text);

// Refuses an output path that is an input, or whose folder does not exist,
// or whose extension is not one of `extensions` (lowercase, with the dot).
void checkOutputPath(const std::filesystem::path& out, const std::vector<std::string>& extensions,
                     const std::vector<std::filesystem::path>& inputs, const std::string& what);

// An output folder (truth's --out, diff's and sweep's --report): it may
// exist, as a folder, else its parent must. Nothing is created. Throws
// UsageError naming `flag`.
void checkOutputFolder(const std::filesystem::path& folder, const std::string& flag);
// Creates the checked folder if it is missing. Throws OutputError.
void makeOutputFolder(const std::filesystem::path& folder);

void printNote(const std::string& line);

}  // namespace sl::cli
