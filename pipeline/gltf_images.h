// Internal to the glTF loader: images, decoded only when a material needs them.
//
// tinygltf calls its image loader while it parses. We install our own
// (TinyGLTF::SetImageLoader) that only keeps the bytes, and decode after the
// model has been checked, for two reasons:
//  - for an image stored in a bufferView, tinygltf 2.7 passes
//    &buffer.data[bufferView.byteOffset] with bufferView.byteLength without
//    checking either against the buffer (tiny_gltf.h, "11. Parse Image"), so
//    those bytes may not be read until bufferViewBytes() has checked the view;
//  - only base-colour textures are used, so normal or occlusion maps are
//    never decoded.
// Decoding itself is tinygltf's default (tinygltf::LoadImageData, stb_image),
// called only after the PNG or JPEG header (the formats glTF 2.0 §3.8.3
// allows) has been read and width * height <= limits::kMaxImagePixels.
#pragma once

#include "pipeline/scene.h"

#include <tiny_gltf.h>

#include <map>
#include <string>
#include <vector>

namespace sl::gltf {

/// Encoded bytes of images given by URI (file or data URI), by image index.
/// Images in bufferViews are read from the model when decoded.
struct DeferredImages {
  std::map<int, std::vector<unsigned char>> uriBytes;
};

/// A tinygltf::LoadImageDataFunction; user data is a DeferredImages*.
bool deferImage(tinygltf::Image* image, int imageIndex, std::string* err, std::string* warn, int reqWidth,
                int reqHeight, const unsigned char* bytes, int size, void* user);

/// Width and height from a PNG IHDR or JPEG SOFn header, or {0, 0} when the
/// bytes are neither format or the header is cut short.
struct ImageSize {
  int width = 0;
  int height = 0;
};
ImageSize sniffImageSize(const unsigned char* bytes, uint64_t size);

/// Decodes image `imageIndex` as a base-colour texture: RGB from sRGB to
/// linear (§3.9.2), alpha linear. Throws FormatError when the image is
/// missing, of another format, too large, or does not decode.
Texture decodeBaseColorImage(const tinygltf::Model& model, int imageIndex, const DeferredImages& images);

}  // namespace sl::gltf
