// Image files (OpenImageIO) and the sRGB transfer function.
//
// Writes are atomic: the image goes to a temporary file in the same folder
// (".<name>.tmp-<pid>-<n>.<ext>", the real extension last so OpenImageIO
// picks the format), which is renamed over the target only once complete.
// A reader of the path therefore sees the old file or the whole new one,
// never a partial image; on failure the temporary is removed and OutputError
// is thrown.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

namespace sl {

/// 8-bit RGBA, row 0 at the top, 4 bytes per pixel, no padding.
struct ImageRgba8 {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;
};

/// Float image with any number of named channels, interleaved, row 0 at the top.
struct ImageFloat {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> data;                ///< width * height * channels
  std::vector<std::string> channelNames;  ///< empty, or one per channel ("R", "G", "B", "A", "Z", ...)
};

/// Throws OutputError naming the path (missing folder: "output folder does not exist: ...").
void writePng(const std::filesystem::path& path, const ImageRgba8& image);
/// 32-bit float OpenEXR, lossless. Throws OutputError.
void writeExr(const std::filesystem::path& path, const ImageFloat& image);
/// Any format OpenImageIO reads, as floats. Throws InputError.
ImageFloat readImageFloat(const std::filesystem::path& path);

// ---- sRGB transfer function (IEC 61966-2-1) ------------------------------------

/// Linear [0, 1] to 8-bit sRGB: clamps (NaN to 0), encodes, rounds to nearest.
/// Writes text (JSON, CSV, HTML) the same way: a temporary file in the same
/// folder, renamed into place. Throws OutputError.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

/// EXR channel names for one value per light: "Y" for a single light, else
/// "light0", "light1", ...
std::vector<std::string> lightChannelNames(int lightCount);

uint8_t linearToSrgb8(float linear);
/// A linear RGBA plane (row 0 at the top) as 8-bit sRGB with straight alpha.
ImageRgba8 srgbImage(const std::vector<glm::vec4>& linear, int width, int height);
/// Linear [0, 1] to sRGB [0, 1], clamped.
float linearToSrgb(float linear);
/// 8-bit sRGB to linear [0, 1].
float srgb8ToLinear(uint8_t encoded);
/// sRGB [0, 1] to linear [0, 1], clamped.
float srgbToLinear(float encoded);

}  // namespace sl
