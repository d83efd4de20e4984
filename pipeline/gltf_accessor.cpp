#include "pipeline/gltf_accessor.h"

#include "pipeline/gltf_common.h"
#include "pipeline/limits.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <initializer_list>

namespace sl::gltf {

// Buffer data is little-endian (glTF 2.0 §3.6.1.1); we copy it as is.
static_assert(std::endian::native == std::endian::little, "the accessor reader assumes a little-endian host");

namespace {

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// ---- Overflow-checked 64-bit arithmetic -------------------------------------

bool addOverflows(uint64_t a, uint64_t b, uint64_t* sum) { return __builtin_add_overflow(a, b, sum); }
bool mulOverflows(uint64_t a, uint64_t b, uint64_t* product) { return __builtin_mul_overflow(a, b, product); }

// ---- Element types (§3.6.2.2) ------------------------------------------------

int componentSize(int componentType) {
  switch (componentType) {
    case kByte:
    case kUnsignedByte: return 1;
    case kShort:
    case kUnsignedShort: return 2;
    case kUnsignedInt:
    case kFloat: return 4;
    default: return 0;  // includes signed int (5124), which glTF 2.0 does not allow
  }
}

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;  // matrices are never read by the loader
  }
}

// What one use requires of an accessor.
struct Rule {
  const char* name;
  int type;
  std::initializer_list<int> componentTypes;
  bool integersMustBeNormalized;
  bool vertexAttribute;  // may be strided; elements 4-byte aligned (§3.6.2.4)
};

const Rule& ruleFor(AccessorUse use) {
  static const Rule kPosition{"POSITION", TINYGLTF_TYPE_VEC3, {kFloat}, false, true};
  static const Rule kNormal{"NORMAL", TINYGLTF_TYPE_VEC3, {kFloat}, false, true};
  static const Rule kTexcoord{"TEXCOORD_0", TINYGLTF_TYPE_VEC2, {kFloat, kUnsignedByte, kUnsignedShort}, true, true};
  switch (use) {
    case AccessorUse::Position: return kPosition;
    case AccessorUse::Normal: return kNormal;
    case AccessorUse::Texcoord: return kTexcoord;
  }
  return kPosition;
}

const Rule kIndices{"indices", TINYGLTF_TYPE_SCALAR, {kUnsignedByte, kUnsignedShort, kUnsignedInt}, false, false};

struct Layout {
  uint64_t count = 0;
  int components = 0;
  int componentType = 0;
  uint64_t componentBytes = 0;
  uint64_t elementBytes = 0;
};

Layout checkLayout(const tinygltf::Accessor& a, int index, const Rule& rule) {
  if (a.type != rule.type || componentCount(a.type) == 0)
    fail("accessor {} used as {} has the wrong type (code {})", index, rule.name, a.type);
  if (std::find(rule.componentTypes.begin(), rule.componentTypes.end(), a.componentType) == rule.componentTypes.end())
    fail("accessor {} used as {} has a component type ({}) glTF does not allow there", index, rule.name,
         a.componentType);
  const bool isInteger = a.componentType != kFloat;
  if (a.normalized && (!isInteger || a.componentType == kUnsignedInt))
    fail("accessor {} is normalized but its components are float or unsigned int", index);
  if (isInteger && rule.integersMustBeNormalized && !a.normalized)
    fail("accessor {} used as {} has integer components that are not normalized", index, rule.name);
  if (a.count == 0) fail("accessor {} has count 0", index);
  if (a.count > limits::kMaxAccessorElements)
    fail("accessor {} declares {} elements, more than the limit {}", index, a.count, limits::kMaxAccessorElements);

  Layout layout;
  layout.count = a.count;
  layout.components = componentCount(a.type);
  layout.componentType = a.componentType;
  layout.componentBytes = uint64_t(componentSize(a.componentType));
  layout.elementBytes = layout.componentBytes * uint64_t(layout.components);
  return layout;
}

// Where the first element starts and how far apart elements are.
struct Strided {
  const unsigned char* first = nullptr;
  uint64_t stride = 0;
};

Strided locateDense(const tinygltf::Model& model, const tinygltf::Accessor& a, int index, const Layout& layout,
                    const Rule& rule) {
  const ByteSpan view = bufferViewBytes(model, a.bufferView);
  const tinygltf::BufferView& bufferView = model.bufferViews[size_t(a.bufferView)];

  // Stride: tightly packed unless the view says otherwise (§3.6.2.4).
  uint64_t stride = layout.elementBytes;
  if (bufferView.byteStride != 0) {
    if (!rule.vertexAttribute)
      fail(
          "accessor {} ({}) uses bufferView {}, which has a byteStride; only vertex attributes may (glTF 2.0 §3.6.1.1)",
          index, rule.name, a.bufferView);
    if (bufferView.byteStride < layout.elementBytes)
      fail("accessor {}: bufferView {} byteStride {} is smaller than the element ({} bytes)", index, a.bufferView,
           bufferView.byteStride, layout.elementBytes);
    if (bufferView.byteStride % 4 != 0)
      fail("accessor {}: bufferView {} byteStride {} is not a multiple of 4", index, a.bufferView,
           bufferView.byteStride);
    stride = bufferView.byteStride;
  }

  // Alignment (§3.6.2.4): to the component size, and to 4 bytes for vertex attributes.
  const uint64_t alignment = rule.vertexAttribute ? 4 : layout.componentBytes;
  if (a.byteOffset % alignment != 0 || (bufferView.byteOffset + a.byteOffset) % layout.componentBytes != 0)
    fail("accessor {}: byteOffset {} is not aligned to {} bytes", index, a.byteOffset, alignment);

  // Fit (§3.6.2.4): byteOffset + stride * (count - 1) + elementSize <= bufferView.byteLength.
  uint64_t lastStart = 0, end = 0;
  if (mulOverflows(stride, layout.count - 1, &lastStart) || addOverflows(lastStart, a.byteOffset, &lastStart) ||
      addOverflows(lastStart, layout.elementBytes, &end) || end > view.size)
    fail(
        "accessor {} ({} elements of {} bytes, stride {}, byteOffset {}) runs past the end of bufferView {} ({} bytes)",
        index, layout.count, layout.elementBytes, stride, a.byteOffset, a.bufferView, view.size);
  return {view.data + a.byteOffset, stride};
}

// ---- Component decoding -----------------------------------------------------

template <class T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

// int-to-float decoding of §3.11 for normalized integers.
float decodeFloat(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case kFloat: return load<float>(p);
    case kUnsignedByte: return normalized ? float(p[0]) / 255.0f : float(p[0]);
    case kUnsignedShort: {
      const uint16_t v = load<uint16_t>(p);
      return normalized ? float(v) / 65535.0f : float(v);
    }
    case kByte: {
      const int8_t v = load<int8_t>(p);
      return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
    }
    case kShort: {
      const int16_t v = load<int16_t>(p);
      return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
    }
    case kUnsignedInt: return float(load<uint32_t>(p));
    default: return 0.0f;
  }
}

uint32_t decodeUnsigned(const unsigned char* p, int componentType) {
  switch (componentType) {
    case kUnsignedByte: return p[0];
    case kUnsignedShort: return load<uint16_t>(p);
    case kUnsignedInt: return load<uint32_t>(p);
    default: return 0;
  }
}

// ---- Sparse substitution (§3.6.2.3) ------------------------------------------

template <class T, class Decode>
void applySparse(const tinygltf::Model& model, const tinygltf::Accessor& a, int index, const Layout& layout,
                 std::vector<T>& out, Decode decode) {
  const auto& sparse = a.sparse;
  if (sparse.count < 1 || uint64_t(sparse.count) > layout.count)
    fail("accessor {}: sparse count {} is not in 1..{}", index, sparse.count, layout.count);
  const uint64_t count = uint64_t(sparse.count);

  // Indices and values are tightly packed runs in views without a stride.
  const int indexType = sparse.indices.componentType;
  if (indexType != kUnsignedByte && indexType != kUnsignedShort && indexType != kUnsignedInt)
    fail("accessor {}: sparse indices have component type {}, not an unsigned integer", index, indexType);
  auto sparseRun = [&](int viewIndex, int byteOffset, uint64_t elementBytes, const char* what) {
    const ByteSpan view = bufferViewBytes(model, viewIndex);
    if (model.bufferViews[size_t(viewIndex)].byteStride != 0)
      fail("accessor {}: sparse {} bufferView {} must not have a byteStride", index, what, viewIndex);
    uint64_t end = 0;
    if (byteOffset < 0 || mulOverflows(count, elementBytes, &end) || addOverflows(end, uint64_t(byteOffset), &end) ||
        end > view.size)
      fail("accessor {}: sparse {} run past the end of bufferView {}", index, what, viewIndex);
    return view.data + byteOffset;
  };
  const uint64_t indexBytes = uint64_t(componentSize(indexType));
  const unsigned char* indices = sparseRun(sparse.indices.bufferView, sparse.indices.byteOffset, indexBytes, "indices");
  const unsigned char* values =
      sparseRun(sparse.values.bufferView, sparse.values.byteOffset, layout.elementBytes, "values");

  // Substitute, checking the indices are in range and strictly increasing.
  uint64_t previous = 0;
  for (uint64_t k = 0; k < count; ++k) {
    const uint64_t target = decodeUnsigned(indices + k * indexBytes, indexType);
    if (target >= layout.count)
      fail("accessor {}: sparse index {} is out of range (count {})", index, target, layout.count);
    if (k > 0 && target <= previous) fail("accessor {}: sparse indices are not strictly increasing", index);
    previous = target;
    for (int c = 0; c < layout.components; ++c)
      out[target * uint64_t(layout.components) + uint64_t(c)] =
          decode(values + k * layout.elementBytes + uint64_t(c) * layout.componentBytes);
  }
}

// ---- The one read loop ---------------------------------------------------------

template <class T, class Decode>
std::vector<T> readAccessor(const tinygltf::Model& model, int index, const Rule& rule, Decode decode) {
  const tinygltf::Accessor& a = at(model.accessors, index, "accessor");
  const Layout layout = checkLayout(a, index, rule);
  // No overflow: count <= 2^28 and components <= 4.
  std::vector<T> out(size_t(layout.count) * size_t(layout.components), T{});

  if (a.bufferView >= 0) {
    const Strided source = locateDense(model, a, index, layout, rule);
    for (uint64_t i = 0; i < layout.count; ++i) {
      const unsigned char* element = source.first + i * source.stride;
      for (int c = 0; c < layout.components; ++c)
        out[i * uint64_t(layout.components) + uint64_t(c)] = decode(element + uint64_t(c) * layout.componentBytes);
    }
  }
  // Without a bufferView a sparse accessor starts as zeros (§3.6.2.3), and so
  // does one without sparse data either: §3.6.2.5 leaves its data to
  // "external means (e.g., via extensions)", none of which we support, and
  // zeros are what other viewers draw. `out` is zeros already.
  if (a.sparse.isSparse) applySparse(model, a, index, layout, out, decode);
  return out;
}

}  // namespace

ByteSpan bufferViewBytes(const tinygltf::Model& model, int bufferViewIndex) {
  const tinygltf::BufferView& view = at(model.bufferViews, bufferViewIndex, "bufferView");
  const tinygltf::Buffer& buffer = at(model.buffers, view.buffer, "buffer");
  uint64_t end = 0;
  if (view.byteLength == 0) fail("bufferView {} has byteLength 0", bufferViewIndex);
  if (addOverflows(view.byteOffset, view.byteLength, &end) || end > buffer.data.size())
    fail("bufferView {} (bytes {} to {}) runs past the end of buffer {} ({} bytes)", bufferViewIndex, view.byteOffset,
         end, view.buffer, buffer.data.size());
  return {buffer.data.data() + view.byteOffset, view.byteLength};
}

bool readsAsZeros(const tinygltf::Model& model, int accessorIndex) {
  const tinygltf::Accessor& a = at(model.accessors, accessorIndex, "accessor");
  return a.bufferView < 0 && !a.sparse.isSparse;
}

std::vector<float> readFloatAccessor(const tinygltf::Model& model, int accessorIndex, AccessorUse use) {
  const tinygltf::Accessor& a = at(model.accessors, accessorIndex, "accessor");
  const int componentType = a.componentType;
  const bool normalized = a.normalized;
  return readAccessor<float>(model, accessorIndex, ruleFor(use),
                             [=](const unsigned char* p) { return decodeFloat(p, componentType, normalized); });
}

std::vector<uint32_t> readIndexAccessor(const tinygltf::Model& model, int accessorIndex) {
  const int componentType = at(model.accessors, accessorIndex, "accessor").componentType;
  return readAccessor<uint32_t>(model, accessorIndex, kIndices,
                                [=](const unsigned char* p) { return decodeUnsigned(p, componentType); });
}

}  // namespace sl::gltf
