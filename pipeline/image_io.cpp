#include "pipeline/image_io.h"

#include "pipeline/errors.h"
#include "pipeline/limits.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <system_error>

namespace sl {

namespace fs = std::filesystem;

namespace {

// ---- Atomic write ----------------------------------------------------------------

fs::path temporarySibling(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name =
      fmt::format(".{}.tmp-{}-{}{}", path.filename().string(), ::getpid(), counter++, path.extension().string());
  return path.parent_path() / name;
}

// Writes with OpenImageIO to a temporary file, then renames it into place.
void writeAtomically(const fs::path& path, const OIIO::ImageSpec& spec, const void* pixels) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw OutputError("output folder does not exist: " + folder.string());

  const fs::path temporary = temporarySibling(path);
  auto failWith = [&](const std::string& why) {
    fs::remove(temporary, ec);
    throw OutputError(fmt::format("cannot write {}: {}", path.string(), why));
  };

  // Encode the whole image into the temporary file.
  auto out = OIIO::ImageOutput::create(temporary.string());
  if (!out) failWith("no image writer for this extension (" + OIIO::geterror() + ")");
  if (!out->open(temporary.string(), spec)) failWith(out->geterror());
  if (!out->write_image(spec.format, pixels)) {
    const std::string why = out->geterror();
    out->close();
    failWith(why);
  }
  if (!out->close()) failWith(out->geterror());

  // Same folder, so rename() replaces the target atomically (POSIX rename(2)).
  fs::rename(temporary, path, ec);
  if (ec) failWith(ec.message());
}

void checkLayout(const fs::path& path, int width, int height, int channels, size_t values) {
  if (width <= 0 || height <= 0 || channels <= 0 || values != size_t(width) * size_t(height) * size_t(channels))
    throw OutputError(fmt::format("cannot write {}: image is {} x {} x {} but holds {} values", path.string(), width,
                                  height, channels, values));
}

}  // namespace

void writePng(const fs::path& path, const ImageRgba8& image) {
  checkLayout(path, image.width, image.height, 4, image.rgba.size());
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  // Our RGBA is straight (unassociated) alpha, as PNG stores it; without this
  // OpenImageIO assumes premultiplied data and divides colour by alpha.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  writeAtomically(path, spec, image.rgba.data());
}

void writeExr(const fs::path& path, const ImageFloat& image) {
  checkLayout(path, image.width, image.height, image.channels, image.data.size());
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  if (!image.channelNames.empty()) {
    if (image.channelNames.size() != size_t(image.channels))
      throw OutputError(fmt::format("cannot write {}: {} channel names for {} channels", path.string(),
                                    image.channelNames.size(), image.channels));
    spec.channelnames = image.channelNames;
  }
  spec.attribute("compression", "zip");  // lossless
  // OpenImageIO's EXR writer stamps the current time unless DateTime is set;
  // an empty value leaves it out, so the same frame gives the same bytes.
  spec.attribute("DateTime", "");
  writeAtomically(path, spec, image.data.data());
}

ImageFloat readImageFloat(const fs::path& path) {
  // Keep alpha as stored (unassociated for PNG) instead of premultiplying.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) throw InputError(fmt::format("cannot read image {}: {}", path.string(), OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  const uint64_t pixels = uint64_t(std::max(spec.width, 0)) * uint64_t(std::max(spec.height, 0));
  if (pixels == 0 || spec.nchannels <= 0 || pixels > limits::kMaxImagePixels)
    throw InputError(fmt::format("cannot read image {}: unsupported size {} x {} x {}", path.string(), spec.width,
                                 spec.height, spec.nchannels));

  ImageFloat image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.channelNames = spec.channelnames;
  image.data.resize(pixels * uint64_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.data.data()))
    throw InputError(fmt::format("cannot read image {}: {}", path.string(), in->geterror()));
  return image;
}

// ---- sRGB (IEC 61966-2-1) ------------------------------------------------------

namespace {
double encodeSrgb(float linear) {
  const double x = std::isnan(linear) ? 0.0 : std::clamp(double(linear), 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}
}  // namespace

float linearToSrgb(float linear) { return float(encodeSrgb(linear)); }

uint8_t linearToSrgb8(float linear) { return uint8_t(std::lround(encodeSrgb(linear) * 255.0)); }

float srgbToLinear(float encoded) {
  const double c = std::isnan(encoded) ? 0.0 : std::clamp(double(encoded), 0.0, 1.0);
  return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

void writeTextFile(const fs::path& path, const std::string& text) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw OutputError("output folder does not exist: " + folder.string());
  const fs::path temporary = temporarySibling(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) {
      fs::remove(temporary, ec);
      throw OutputError("cannot write " + path.string());
    }
  }
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw OutputError("cannot write " + path.string() + ": " + ec.message());
  }
}

std::vector<std::string> lightChannelNames(int lightCount) {
  std::vector<std::string> names;
  for (int l = 0; l < lightCount; ++l) names.push_back(lightCount == 1 ? "Y" : fmt::format("light{}", l));
  return names;
}

ImageRgba8 srgbImage(const std::vector<glm::vec4>& linear, int width, int height) {
  ImageRgba8 image{width, height, std::vector<uint8_t>(linear.size() * 4)};
  for (size_t p = 0; p < linear.size(); ++p) {
    for (int c = 0; c < 3; ++c) image.rgba[4 * p + size_t(c)] = linearToSrgb8(linear[p][c]);
    image.rgba[4 * p + 3] = uint8_t(std::lround(std::clamp(linear[p].a, 0.0f, 1.0f) * 255.0f));
  }
  return image;
}

float srgb8ToLinear(uint8_t encoded) { return srgbToLinear(float(encoded) / 255.0f); }

}  // namespace sl
