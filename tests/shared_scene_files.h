// The scenes in ../shared/scenes, for tests parameterized over every one.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sl::test {

// Every .glb and .gltf file one folder below `scenes` (one folder per
// scene), sorted; empty when the folder is missing.
inline std::vector<std::filesystem::path> sharedSceneFiles(const std::filesystem::path& scenes) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(scenes)) return files;
  for (const auto& folder : std::filesystem::directory_iterator(scenes)) {
    if (!folder.is_directory()) continue;
    for (const auto& entry : std::filesystem::directory_iterator(folder.path())) {
      const auto ext = entry.path().extension();
      if (ext == ".glb" || ext == ".gltf") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The test name of a scene file: its stem, with every other character than
// letters and digits made '_' (gtest's rule for parameter names).
inline std::string sceneTestName(const testing::TestParamInfo<std::filesystem::path>& info) {
  std::string name = info.param.stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

}  // namespace sl::test
