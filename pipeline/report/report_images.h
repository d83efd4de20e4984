// The pictures of a diff report: the frame as 8-bit sRGB, the colour-coded
// error maps with their legends, the worst tiles cropped and enlarged, and
// PNG files encoded in memory as data URIs for a self-contained page.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "pipeline/image_io.h"
#include "pipeline/report/classify.h"

namespace sl::report {

struct LegendEntry {
  std::string label;
  uint8_t r, g, b;
};

// The class of each pixel in a colour (classLegend()); correct pixels show the
// technique's image in dimmed grey, so that the errors stand out in context.
ImageRgba8 errorMap(const Classification& classification, const ImageRgba8& techniqueImage);
std::vector<LegendEntry> classLegend();

// The cause of each false pixel: aliasing (a true boundary near) or
// bias/algorithm; everything else dimmed grey (causeLegend()).
ImageRgba8 causeMap(const Classification& classification, const ImageRgba8& techniqueImage);
std::vector<LegendEntry> causeLegend();

// The stencil fill per pixel (Frame::stencilFill) as a heat map: one colour
// per power-of-two band of fragments (fillLegend()), pixels with none as
// the technique's image in dimmed grey.
ImageRgba8 fillHeatMap(const std::vector<uint32_t>& fill, const ImageRgba8& techniqueImage);
std::vector<LegendEntry> fillLegend();

struct Tile {
  int x = 0, y = 0, width = 0, height = 0;
  int64_t falsePixels = 0;
};
// The `count` tiles of side tileSize with the most false pixels, most first
// (ties: the one first in row order); tiles without any are left out.
std::vector<Tile> worstTiles(const Classification& classification, int tileSize, int count);
// The tile's pixels, each repeated `scale` times in x and y.
ImageRgba8 cropEnlarged(const ImageRgba8& image, const Tile& tile, int scale);

// PNG bytes encoded in memory (OpenImageIO through an IOVecOutput proxy).
// Throws OutputError.
std::vector<unsigned char> encodePng(const ImageRgba8& image);
// RFC 4648 base64 with padding.
std::string base64(const std::vector<unsigned char>& bytes);
// "data:image/png;base64,...".
std::string pngDataUri(const ImageRgba8& image);

}  // namespace sl::report
