// Internal to the glTF loader: the only file access tinygltf is given.
//
// A glTF file names further files by URI (buffers, images; glTF 2.0 §2.8).
// Those URIs are untrusted: tinygltf once expanded them with wordexp(), which
// ran shell commands (CVE-2022-3008), and it resolves them against both the
// asset folder and the current directory. The callbacks here replace
// tinygltf's defaults so that a URI
//   - is never expanded (no ~, no $VAR, no $(command)),
//   - is refused, and the load fails, when it is absolute, contains "..",
//     starts with '~', or resolves (after symlinks) outside the folder of
//     the asset,
//   - is not found when it is empty or has a scheme ("http:", "file:"),
//   - names a regular file of at most limits::kMaxFileBytes.
#pragma once

#include <tiny_gltf.h>

#include <filesystem>
#include <string>
#include <vector>

namespace sl::gltf {

/// The folder an asset may read from. Passed to the callbacks as user data;
/// records the first refusal so the loader can report why a file was missing.
struct AssetFolder {
  std::string baseDir;                 ///< given to tinygltf as base_dir, absolute
  std::filesystem::path canonicalDir;  ///< baseDir with symlinks resolved
  std::string refusal;                 ///< first refused URI and why; empty if none
};

AssetFolder makeAssetFolder(const std::filesystem::path& assetFile);

/// Callbacks for tinygltf::TinyGLTF::SetFsCallbacks; `folder` must outlive the load.
tinygltf::FsCallbacks safeFsCallbacks(AssetFolder& folder);

/// Reads a whole file; throws FormatError when it is missing, not a regular
/// file, empty, or larger than limits::kMaxFileBytes.
std::vector<unsigned char> readWholeFileLimited(const std::filesystem::path& file);

}  // namespace sl::gltf
