#include "pipeline/report/report_images.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "pipeline/errors.h"

namespace sl::report {

// ---- Error maps ------------------------------------------------------------------

namespace {

using Rgb = std::array<uint8_t, 3>;

// One colour per PixelClass, in enum order; correct classes are drawn grey.
constexpr std::array<Rgb, size_t(PixelClass::Count)> kClassColor = {{
    {24, 24, 28},     // background
    {255, 0, 255},    // excluded: magenta
    {60, 64, 92},     // facing away from the light: slate
    {0, 0, 0},        // correct lit (grey image)
    {0, 0, 0},        // correct shadowed (grey image)
    {230, 30, 30},    // acne: red
    {255, 160, 0},    // other false shadow: orange
    {30, 110, 255},   // contact false light: blue
    {0, 210, 200},    // other false light: cyan
}};
constexpr Rgb kAliasingColor = {255, 230, 0}, kBiasColor = {170, 60, 220};

// The technique's pixel as a dimmed grey (luma of sRGB values, Rec. 601).
Rgb dimmedGrey(const ImageRgba8& image, size_t p) {
  const uint8_t* px = &image.rgba[4 * p];
  const int luma = (299 * px[0] + 587 * px[1] + 114 * px[2]) / 1000;
  const uint8_t grey = uint8_t(40 + luma * 120 / 255);
  return {grey, grey, grey};
}

void put(ImageRgba8& image, size_t p, const Rgb& rgb) {
  std::copy(rgb.begin(), rgb.end(), image.rgba.begin() + std::ptrdiff_t(4 * p));
  image.rgba[4 * p + 3] = 255;
}

}  // namespace

ImageRgba8 errorMap(const Classification& classification, const ImageRgba8& techniqueImage) {
  ImageRgba8 image{classification.width, classification.height, std::vector<uint8_t>(techniqueImage.rgba.size())};
  for (size_t p = 0; p < classification.pixelClass.size(); ++p) {
    const PixelClass c = classification.pixelClass[p];
    const bool correct = c == PixelClass::CorrectLit || c == PixelClass::CorrectShadowed;
    put(image, p, correct ? dimmedGrey(techniqueImage, p) : kClassColor[size_t(c)]);
  }
  return image;
}

std::vector<LegendEntry> classLegend() {
  auto entry = [](const char* label, PixelClass c) {
    const Rgb& rgb = kClassColor[size_t(c)];
    return LegendEntry{label, rgb[0], rgb[1], rgb[2]};
  };
  return {entry("false shadow: self-shadowing acne", PixelClass::FalseShadowAcne),
          entry("false shadow: other", PixelClass::FalseShadowOther),
          entry("false light: leaking / peter-panning at contact", PixelClass::FalseLightContact),
          entry("false light: other", PixelClass::FalseLightOther),
          entry("excluded: primary ray disagrees", PixelClass::Excluded),
          entry("not judged: faces away from the light", PixelClass::FacingAway),
          LegendEntry{"correct (the image, grey)", 120, 120, 120},
          entry("background", PixelClass::Background)};
}

ImageRgba8 causeMap(const Classification& classification, const ImageRgba8& techniqueImage) {
  ImageRgba8 image{classification.width, classification.height, std::vector<uint8_t>(techniqueImage.rgba.size())};
  for (size_t p = 0; p < classification.pixelClass.size(); ++p) {
    const PixelClass c = classification.pixelClass[p];
    if (isFalse(c)) {
      put(image, p, classification.nearBoundary[p] ? kAliasingColor : kBiasColor);
    } else if (c == PixelClass::Background || c == PixelClass::Excluded || c == PixelClass::FacingAway) {
      put(image, p, kClassColor[size_t(c)]);
    } else {
      put(image, p, dimmedGrey(techniqueImage, p));
    }
  }
  return image;
}

std::vector<LegendEntry> causeLegend() {
  return {LegendEntry{"false, near a true shadow boundary: aliasing", kAliasingColor[0], kAliasingColor[1],
                      kAliasingColor[2]},
          LegendEntry{"false, away from boundaries: bias / algorithm", kBiasColor[0], kBiasColor[1], kBiasColor[2]},
          LegendEntry{"correct (the image, grey)", 120, 120, 120}};
}

// ---- Fill heat map ----------------------------------------------------------------

namespace {

// Bands of fragments per pixel: 1, 2-3, 4-7, ..., 128 and more (a viridis-
// like ramp, dark blue to yellow, then red for the last band).
constexpr std::array<Rgb, 8> kFillBandColor = {{
    {40, 30, 110}, {40, 70, 150}, {30, 115, 160}, {30, 155, 140},
    {80, 190, 100}, {170, 215, 50}, {250, 230, 30}, {235, 40, 30},
}};

size_t fillBand(uint32_t fragments) {
  size_t band = 0;
  while (band + 1 < kFillBandColor.size() && (fragments >> (band + 1)) != 0) ++band;
  return band;
}

}  // namespace

ImageRgba8 fillHeatMap(const std::vector<uint32_t>& fill, const ImageRgba8& techniqueImage) {
  ImageRgba8 image{techniqueImage.width, techniqueImage.height, std::vector<uint8_t>(techniqueImage.rgba.size())};
  for (size_t p = 0; p < fill.size(); ++p)
    put(image, p, fill[p] == 0 ? dimmedGrey(techniqueImage, p) : kFillBandColor[fillBand(fill[p])]);
  return image;
}

std::vector<LegendEntry> fillLegend() {
  std::vector<LegendEntry> entries;
  for (size_t band = 0; band < kFillBandColor.size(); ++band) {
    const uint32_t lo = 1u << band, hi = (2u << band) - 1;
    const std::string label = band + 1 == kFillBandColor.size() ? std::to_string(lo) + " or more"
                              : lo == hi                          ? std::to_string(lo)
                                                                  : std::to_string(lo) + " to " + std::to_string(hi);
    entries.push_back({label + " fragments", kFillBandColor[band][0], kFillBandColor[band][1], kFillBandColor[band][2]});
  }
  entries.push_back({"none (the image, grey)", 120, 120, 120});
  return entries;
}

// ---- Worst tiles -----------------------------------------------------------------

std::vector<Tile> worstTiles(const Classification& classification, int tileSize, int count) {
  const int width = classification.width, height = classification.height;
  std::vector<Tile> tiles;
  for (int y0 = 0; y0 < height; y0 += tileSize) {
    for (int x0 = 0; x0 < width; x0 += tileSize) {
      Tile tile{x0, y0, std::min(tileSize, width - x0), std::min(tileSize, height - y0), 0};
      for (int y = y0; y < y0 + tile.height; ++y)
        for (int x = x0; x < x0 + tile.width; ++x)
          tile.falsePixels += isFalse(classification.pixelClass[size_t(y) * size_t(width) + size_t(x)]);
      if (tile.falsePixels > 0) tiles.push_back(tile);
    }
  }
  // Stable: equal counts keep row order.
  std::stable_sort(tiles.begin(), tiles.end(), [](const Tile& a, const Tile& b) { return a.falsePixels > b.falsePixels; });
  if (tiles.size() > size_t(count)) tiles.resize(size_t(count));
  return tiles;
}

ImageRgba8 cropEnlarged(const ImageRgba8& image, const Tile& tile, int scale) {
  ImageRgba8 crop{tile.width * scale, tile.height * scale, {}};
  crop.rgba.resize(size_t(crop.width) * size_t(crop.height) * 4);
  for (int y = 0; y < crop.height; ++y) {
    for (int x = 0; x < crop.width; ++x) {
      const size_t from = (size_t(tile.y + y / scale) * size_t(image.width) + size_t(tile.x + x / scale)) * 4;
      const size_t to = (size_t(y) * size_t(crop.width) + size_t(x)) * 4;
      std::copy_n(image.rgba.begin() + std::ptrdiff_t(from), 4, crop.rgba.begin() + std::ptrdiff_t(to));
    }
  }
  return crop;
}

// ---- PNG in memory -----------------------------------------------------------------

std::vector<unsigned char> encodePng(const ImageRgba8& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
    throw OutputError("cannot encode PNG: bad image size");
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("memory.png");
  if (!out) throw OutputError("cannot encode PNG: " + OIIO::geterror());
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha, as PNG stores it
  if (!out->set_ioproxy(&proxy) || !out->open("memory.png", spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.rgba.data()) || !out->close()) {
    throw OutputError("cannot encode PNG: " + out->geterror());
  }
  return bytes;
}

std::string base64(const std::vector<unsigned char>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  // Whole groups of three bytes become four characters.
  for (; i + 3 <= bytes.size(); i += 3) {
    const uint32_t v = uint32_t(bytes[i]) << 16 | uint32_t(bytes[i + 1]) << 8 | uint32_t(bytes[i + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) text += kAlphabet[(v >> shift) & 63];
  }
  // One or two bytes left: padded with '='.
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    const uint32_t v = uint32_t(bytes[i]) << 16 | (rest == 2 ? uint32_t(bytes[i + 1]) << 8 : 0u);
    text += kAlphabet[(v >> 18) & 63];
    text += kAlphabet[(v >> 12) & 63];
    text += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    text += '=';
  }
  return text;
}

std::string pngDataUri(const ImageRgba8& image) { return "data:image/png;base64," + base64(encodePng(image)); }

}  // namespace sl::report
