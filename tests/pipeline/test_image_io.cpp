// Image files: PNG and EXR round trips, atomic writes, the sRGB curve.
#include "gltf_fixture.h"
#include "pipeline/errors.h"
#include "pipeline/image_io.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sl {
namespace {

using test::TempDir;

// The sRGB encoding, IEC 61966-2-1, evaluated directly in double.
double srgbEncode(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055; }

TEST(Srgb, MatchesTheFormulaAtKeyPoints) {
  EXPECT_EQ(linearToSrgb8(0.0f), 0);
  EXPECT_EQ(linearToSrgb8(1.0f), 255);
  EXPECT_EQ(linearToSrgb8(0.0031308f), uint8_t(std::lround(srgbEncode(0.0031308) * 255.0)));  // 10, the knee
  EXPECT_EQ(linearToSrgb8(0.0031308f), 10);
  EXPECT_EQ(linearToSrgb8(0.5f), 188);
  EXPECT_EQ(linearToSrgb8(-1.0f), 0);   // clamped
  EXPECT_EQ(linearToSrgb8(7.0f), 255);  // clamped
  EXPECT_EQ(linearToSrgb8(NAN), 0);
}

TEST(Srgb, DecodeInvertsEncodeForEveryByte) {
  for (int v = 0; v < 256; ++v) EXPECT_EQ(linearToSrgb8(srgb8ToLinear(uint8_t(v))), v);
  EXPECT_EQ(srgb8ToLinear(0), 0.0f);
  EXPECT_EQ(srgb8ToLinear(255), 1.0f);
  EXPECT_NEAR(srgb8ToLinear(188), 0.5, 0.003);
}

TEST(ImageIo, PngRoundTripIsExact) {
  TempDir dir;
  ImageRgba8 image{3, 2, {}};
  for (int i = 0; i < 3 * 2 * 4; ++i) image.rgba.push_back(uint8_t(i * 10));
  const auto path = dir.path() / "out.png";
  writePng(path, image);

  const ImageFloat back = readImageFloat(path);
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 2);
  ASSERT_EQ(back.channels, 4);
  for (size_t i = 0; i < image.rgba.size(); ++i) EXPECT_EQ(std::lround(back.data[i] * 255.0f), image.rgba[i]) << i;
  // Only the image is left in the folder: the temporary was renamed away.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(ImageIo, ExrRoundTripIsExactWithChannelNames) {
  TempDir dir;
  ImageFloat image{4, 3, 1, {}, {"Z"}};
  for (int i = 0; i < 12; ++i) image.data.push_back(0.1f * float(i) - 0.35f);
  image.data[5] = 1e30f;  // depth-like values, far beyond [0, 1]
  const auto path = dir.path() / "depth.exr";
  writeExr(path, image);

  const ImageFloat back = readImageFloat(path);
  ASSERT_EQ(back.width, 4);
  ASSERT_EQ(back.height, 3);
  ASSERT_EQ(back.channels, 1);
  ASSERT_EQ(back.channelNames, std::vector<std::string>{"Z"});
  EXPECT_EQ(back.data, image.data);  // float EXR is lossless
}

TEST(ImageIo, OverwriteReplacesTheWholeFile) {
  TempDir dir;
  const auto path = dir.path() / "a.png";
  writePng(path, ImageRgba8{1, 1, {1, 2, 3, 4}});
  writePng(path, ImageRgba8{2, 1, {5, 6, 7, 8, 9, 10, 11, 12}});
  EXPECT_EQ(readImageFloat(path).width, 2);
}

TEST(ImageIo, MissingFolderThrowsAndCreatesNothing) {
  TempDir dir;
  const auto path = dir.path() / "missing" / "out.png";
  try {
    writePng(path, ImageRgba8{1, 1, {0, 0, 0, 255}});
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("output folder does not exist"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "missing"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(ImageIo, FailedWriteLeavesNoFile) {
  TempDir dir;
  // No writer for this extension: must throw and leave nothing behind.
  EXPECT_THROW(writePng(dir.path() / "out.unknownext", ImageRgba8{1, 1, {0, 0, 0, 255}}), OutputError);
  // Wrong pixel count: refused before any file is made.
  EXPECT_THROW(writePng(dir.path() / "bad.png", ImageRgba8{2, 2, {0, 0, 0, 255}}), OutputError);
  EXPECT_THROW(writeExr(dir.path() / "bad.exr", ImageFloat{1, 1, 2, {0.0f, 1.0f}, {"R"}}), OutputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(ImageIo, ReadingAMissingFileIsAnInputError) {
  TempDir dir;
  EXPECT_THROW(readImageFloat(dir.path() / "none.exr"), InputError);
}

}  // namespace
}  // namespace sl
