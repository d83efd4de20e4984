// Internal to the glTF loader: bounds-checked accessor reads.
//
// tinygltf 2.7 parses accessors but checks almost none of their ranges, so
// every read goes through here, which checks before it touches a byte
// (glTF 2.0 §3.6.2): accessor, bufferView and buffer indices; component
// and element types against the use; alignment; that every element lies in
// its bufferView and the view in its buffer, all in overflow-checked 64-bit
// arithmetic; and sparse substitution (§3.6.2.3), which is supported.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <vector>

namespace sl::gltf {

/// The uses the loader has for accessors, each with the element types glTF
/// 2.0 §3.7.2.1 allows for it (KHR_mesh_quantization's are not supported).
enum class AccessorUse {
  Position,  ///< VEC3 float
  Normal,    ///< VEC3 float
  Texcoord,  ///< VEC2 float, normalized unsigned byte or normalized unsigned short
};

/// The accessor's elements as floats, count * components of them, with
/// normalized integers mapped to [0, 1] (§3.11 table). Throws FormatError.
std::vector<float> readFloatAccessor(const tinygltf::Model& model, int accessorIndex, AccessorUse use);

/// A primitive's index accessor (SCALAR unsigned byte, short or int). Index
/// values are not checked against the vertex count here. Throws FormatError.
std::vector<uint32_t> readIndexAccessor(const tinygltf::Model& model, int accessorIndex);

/// True when the accessor has neither a bufferView nor sparse data: its
/// elements read as zeros (its data would come "by external means", §3.6.2.5).
bool readsAsZeros(const tinygltf::Model& model, int accessorIndex);

/// The bytes of a bufferView after checking that it lies inside its buffer
/// (used for images stored in a bufferView). Throws FormatError.
struct ByteSpan {
  const unsigned char* data = nullptr;
  uint64_t size = 0;
};
ByteSpan bufferViewBytes(const tinygltf::Model& model, int bufferViewIndex);

}  // namespace sl::gltf
