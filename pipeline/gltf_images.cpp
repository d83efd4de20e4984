#include "pipeline/gltf_images.h"

#include "pipeline/gltf_accessor.h"
#include "pipeline/gltf_common.h"
#include "pipeline/image_io.h"
#include "pipeline/limits.h"

#include <array>
#include <climits>
#include <cstring>

namespace sl::gltf {

namespace {

uint32_t bigEndian32(const unsigned char* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}
uint32_t bigEndian16(const unsigned char* p) { return uint32_t(p[0]) << 8 | uint32_t(p[1]); }

// PNG (ISO/IEC 15948 §5.2, §11.2.2): 8-byte signature, then the IHDR chunk
// (length, "IHDR", width, height as big-endian 32-bit numbers).
ImageSize pngSize(const unsigned char* bytes, uint64_t size) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 24 || std::memcmp(bytes, kSignature, 8) != 0 || std::memcmp(bytes + 12, "IHDR", 4) != 0) return {};
  const uint32_t width = bigEndian32(bytes + 16), height = bigEndian32(bytes + 20);
  if (width == 0 || height == 0 || width > INT_MAX || height > INT_MAX) return {};
  return {int(width), int(height)};
}

// JPEG (ITU T.81 §B.1): walk the marker segments to the first frame header
// SOFn (C0..CF except C4 DHT, C8 JPG, CC DAC): length, precision, height, width.
ImageSize jpegSize(const unsigned char* bytes, uint64_t size) {
  if (size < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8 || bytes[2] != 0xFF) return {};
  uint64_t pos = 2;
  while (pos + 1 < size) {
    if (bytes[pos] != 0xFF) return {};
    while (pos < size && bytes[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= size) return {};
    const unsigned marker = bytes[pos++];
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length field
    if (marker == 0xD9 || marker == 0xDA || pos + 2 > size) return {};   // EOI or SOS before a frame
    const uint64_t length = bigEndian16(bytes + pos);
    if (length < 2) return {};
    const bool isFrame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (isFrame) {
      if (pos + 7 > size) return {};
      const uint32_t height = bigEndian16(bytes + pos + 3), width = bigEndian16(bytes + pos + 5);
      if (width == 0 || height == 0) return {};
      return {int(width), int(height)};
    }
    pos += length;
  }
  return {};
}

// The encoded bytes of an image, wherever the file keeps them.
ByteSpan encodedBytes(const tinygltf::Model& model, int imageIndex, const DeferredImages& images) {
  const tinygltf::Image& image = at(model.images, imageIndex, "image");
  if (image.bufferView >= 0) return bufferViewBytes(model, image.bufferView);
  auto it = images.uriBytes.find(imageIndex);
  if (it == images.uriBytes.end() || it->second.empty())
    fail("image {} ('{}') could not be read", imageIndex, image.uri);
  return {it->second.data(), it->second.size()};
}

}  // namespace

bool deferImage(tinygltf::Image* image, int imageIndex, std::string* err, std::string*, int, int,
                const unsigned char* bytes, int size, void* user) {
  // bufferView images: the bytes are not bounds-checked yet; read them later.
  if (image->bufferView >= 0) return true;
  if (bytes == nullptr || size <= 0) {
    if (err) *err += "image " + std::to_string(imageIndex) + " is empty\n";
    return false;
  }
  static_cast<DeferredImages*>(user)->uriBytes[imageIndex].assign(bytes, bytes + size);
  return true;
}

ImageSize sniffImageSize(const unsigned char* bytes, uint64_t size) {
  if (const ImageSize png = pngSize(bytes, size); png.width > 0) return png;
  return jpegSize(bytes, size);
}

Texture decodeBaseColorImage(const tinygltf::Model& model, int imageIndex, const DeferredImages& images) {
  const ByteSpan encoded = encodedBytes(model, imageIndex, images);
  if (encoded.size > uint64_t(INT_MAX)) fail("image {} is larger than 2 GiB", imageIndex);

  // Size from the header, before any pixel memory is allocated.
  const ImageSize header = sniffImageSize(encoded.data, encoded.size);
  if (header.width == 0) fail("image {} is not a PNG or JPEG image (glTF 2.0 §3.8.3)", imageIndex);
  const uint64_t pixels = uint64_t(header.width) * uint64_t(header.height);
  if (pixels > limits::kMaxImagePixels)
    fail("image {} is {} x {} pixels, more than the limit of {} Mi pixels", imageIndex, header.width, header.height,
         limits::kMaxImagePixels >> 20);

  // Decode with tinygltf's stb_image loader; null user data = expand to RGBA.
  tinygltf::Image decoded;
  std::string err, warn;
  if (!tinygltf::LoadImageData(&decoded, imageIndex, &err, &warn, 0, 0, encoded.data, int(encoded.size), nullptr))
    fail("image {} does not decode: {}", imageIndex, err.empty() ? "stb_image error" : err.substr(0, err.find('\n')));
  const uint64_t bytesPerChannel = decoded.bits == 16 ? 2 : 1;
  if (decoded.width != header.width || decoded.height != header.height || decoded.component != 4 ||
      (decoded.bits != 8 && decoded.bits != 16) || decoded.image.size() != pixels * 4 * bytesPerChannel)
    fail("image {} decoded to an unexpected layout ({} x {}, {} channels of {} bits)", imageIndex, decoded.width,
         decoded.height, decoded.component, decoded.bits);

  // RGB sRGB-encoded, alpha linear (glTF 2.0 §3.9.2). 8-bit channels go
  // through a table: the same values as srgb8ToLinear, without a pow per texel.
  static const std::array<float, 256> kLinearOf8Bit = [] {
    std::array<float, 256> table{};
    for (int v = 0; v < 256; ++v) table[size_t(v)] = srgb8ToLinear(uint8_t(v));
    return table;
  }();
  Texture texture;
  texture.width = decoded.width;
  texture.height = decoded.height;
  texture.texelsLinear.resize(pixels);
  const unsigned char* in = decoded.image.data();
  for (uint64_t i = 0; i < pixels; ++i) {
    glm::vec4& texel = texture.texelsLinear[i];
    if (bytesPerChannel == 1) {
      const unsigned char* p = in + 4 * i;
      texel = {kLinearOf8Bit[p[0]], kLinearOf8Bit[p[1]], kLinearOf8Bit[p[2]], float(p[3]) / 255.0f};
    } else {
      float channel[4];
      for (int c = 0; c < 4; ++c) {  // stb returns native (little-endian) 16-bit values
        const unsigned char* p = in + 8 * i + 2 * uint64_t(c);
        channel[c] = float(uint32_t(p[0]) | uint32_t(p[1]) << 8) / 65535.0f;
      }
      texel = {srgbToLinear(channel[0]), srgbToLinear(channel[1]), srgbToLinear(channel[2]), channel[3]};
    }
  }
  return texture;
}

}  // namespace sl::gltf
