// The corpus of hostile input (issue 4): malformed glTF and GLB files,
// hostile URIs, and geometry that must render without NaN or a hang. One
// generator feeds every consumer: the loader's unit tests (messages), the
// command-line test (exit status 2, one line, no output written) and the
// geometry test (every technique and the truth stay finite).
//
// Files are built in code from valid assets (gltf_fixture.h), each changing
// one thing, which reads more clearly than a folder of binary files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sl::test {

struct HostileCase {
  std::string name;    // unique, e.g. "accessor-past-its-view"
  std::string file;    // relative to the corpus folder
  bool refused = true;  // refused: exit 2 naming `expect`; else it renders, its log containing `expect`
  std::string expect;  // substring of the one-line error, or of a load note ("" for none)
  std::string canary;  // relative path that must never come to exist ("" for none)
};

// Writes every case under `dir` (created if needed) and returns them in a
// fixed order. A case's own files live in a folder of its own.
std::vector<HostileCase> writeHostileCorpus(const std::filesystem::path& dir);

}  // namespace sl::test
