#include "pipeline/gltf_fs.h"

#include "pipeline/gltf_common.h"
#include "pipeline/limits.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <system_error>

namespace sl::gltf {

namespace fs = std::filesystem;

namespace {

// A URI scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" (RFC 3986
// §3.1). glTF 2.0 §2.8 only requires relative paths; we read nothing else.
bool hasScheme(const std::string& uri) {
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (char c : uri) {
    if (c == ':') return true;
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') return false;
  }
  return false;
}

// Why the URI must never be followed, or empty when it may be. The URI has
// already been percent-decoded by tinygltf, so "%2e%2e" arrives as "..".
std::string unsafeUriProblem(const std::string& uri) {
  if (uri.front() == '/') return "absolute paths are not allowed";
  if (uri.front() == '~') return "paths starting with '~' are not allowed";
  if (uri.find("..") != std::string::npos) return "paths containing '..' are not allowed";
  if (uri.find('\0') != std::string::npos) return "NUL byte in path";
  return {};
}

bool isInside(const fs::path& path, const fs::path& folder) {
  auto [folderEnd, pathIt] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
  return folderEnd == folder.end();
}

// The file tinygltf asks for, if it may be read. tinygltf builds the path
// as JoinPath(base_dir, uri), then retries JoinPath(".", uri): only paths
// under base_dir are considered, which closes the current-directory retry.
// Unsafe URIs are recorded in folder.refusal (the loader then fails);
// unsupported ones (empty, "http:", data URIs tinygltf does not decode) are
// just not found, and tinygltf reports them as missing files.
std::optional<fs::path> resolve(const std::string& requested, AssetFolder& folder) {
  const std::string prefix = folder.baseDir.back() == '/' ? folder.baseDir : folder.baseDir + "/";
  if (requested.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const std::string uri = requested.substr(prefix.size());
  if (uri.empty() || hasScheme(uri)) return std::nullopt;

  auto refuse = [&](const std::string& why) -> std::optional<fs::path> {
    if (folder.refusal.empty()) folder.refusal = fmt::format("refused URI '{}': {}", uri, why);
    return std::nullopt;
  };
  if (std::string why = unsafeUriProblem(uri); !why.empty()) return refuse(why);

  // Resolve symlinks and compare against the asset folder, also resolved.
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::path(requested), ec);
  if (ec) return refuse("cannot resolve path: " + ec.message());
  if (!isInside(resolved, folder.canonicalDir)) return refuse("resolves outside the asset folder");
  return resolved;
}

// ---- tinygltf callbacks (signatures from tiny_gltf.h 2.7) ------------------

std::string expandFilePath(const std::string& path, void*) {
  return path;  // never expand: see the header comment
}

bool fileExists(const std::string& path, void* user) {
  auto resolved = resolve(path, *static_cast<AssetFolder*>(user));
  std::error_code ec;
  return resolved && fs::is_regular_file(*resolved, ec);
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto resolved = resolve(path, *static_cast<AssetFolder*>(user));
  if (!resolved) {
    if (err) *err += "refused to read " + path + "\n";
    return false;
  }
  try {
    *out = readWholeFileLimited(*resolved);
    return true;
  } catch (const FormatError& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
}

bool writeWholeFile(std::string* err, const std::string& path, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the scene loader never writes files: " + path + "\n";
  return false;
}

}  // namespace

AssetFolder makeAssetFolder(const fs::path& assetFile) {
  AssetFolder folder;
  const fs::path dir = fs::absolute(assetFile).lexically_normal().parent_path();
  folder.baseDir = dir.string();
  std::error_code ec;
  folder.canonicalDir = fs::weakly_canonical(dir, ec);
  if (ec) fail("cannot resolve the asset folder {}: {}", folder.baseDir, ec.message());
  return folder;
}

tinygltf::FsCallbacks safeFsCallbacks(AssetFolder& folder) {
  tinygltf::FsCallbacks callbacks{};
  callbacks.FileExists = &fileExists;
  callbacks.ExpandFilePath = &expandFilePath;
  callbacks.ReadWholeFile = &readWholeFile;
  callbacks.WriteWholeFile = &writeWholeFile;
  callbacks.user_data = &folder;
  return callbacks;
}

std::vector<unsigned char> readWholeFileLimited(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail("{} is not a readable file", file.string());
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) fail("cannot read the size of {}: {}", file.string(), ec.message());
  if (size == 0) fail("{} is empty (0 bytes)", file.string());
  if (size > limits::kMaxFileBytes) fail("{} is larger than 1 GiB ({} bytes)", file.string(), size);

  std::vector<unsigned char> bytes(size);
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size));
  if (!in || in.gcount() != std::streamsize(size)) fail("cannot read {}", file.string());
  return bytes;
}

}  // namespace sl::gltf
