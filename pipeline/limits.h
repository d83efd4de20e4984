// Every bound pipeline/ enforces on its inputs, in one place.
//
// Scene files come from outside the program, so each size that decides an
// allocation or a loop is capped here. The caps are far above the largest
// asset in ../shared/scenes (4.3 MiB, about 1 M triangles) and far below
// what would exhaust memory on a workstation.
#pragma once

#include <cstdint>

namespace sl::limits {

/// Largest file read: a .gltf/.glb, an external buffer or an image (bytes).
/// GLB itself cannot exceed 4 GiB; 1 GiB keeps every length in 32 bits, which
/// tinygltf's memory loaders take as unsigned int.
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;

/// Largest image decoded, width * height (pixels). 64 Mi pixels of linear RGBA
/// float texels is 1 GiB.
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{64} << 20;

/// Deepest node hierarchy accepted; a root node has depth 0.
inline constexpr int kMaxNodeDepth = 1024;

/// Deepest nesting of JSON arrays and objects. tinygltf 2.7 copies `extras`
/// recursively, one stack frame per level: some 20,000 levels overflow the
/// stack. A glTF document needs about 10; extras get room to spare.
inline constexpr int kMaxJsonDepth = 256;

/// Most elements one accessor may declare. A bufferView bounds the count of a
/// dense accessor already; this also bounds sparse accessors without one,
/// which glTF 2.0 §3.6.2.3 initialises to zeros of any declared count.
inline constexpr std::uint64_t kMaxAccessorElements = std::uint64_t{1} << 28;

/// Most triangles a loaded scene may hold, summed over instances. Instancing
/// lets a small file describe a huge scene; this caps the world-space copy.
inline constexpr std::uint64_t kMaxSceneTriangles = std::uint64_t{1} << 26;

}  // namespace sl::limits
