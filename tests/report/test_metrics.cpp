// metrics.json round trip, the sweep's grid and files, base64 and in-memory PNG.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "pipeline/image_io.h"
#include "pipeline/report/metrics.h"
#include "pipeline/report/report_images.h"
#include "pipeline/report/sweep.h"

namespace sl::report {
namespace {

DiffMetrics sampleMetrics() {
  DiffMetrics m;
  m.scene = "scene \"with\" quotes.glb";
  m.width = 320;
  m.height = 200;
  m.camera.eye = {1.5f, 2.0f, -3.25f};
  m.camera.farPlane = std::numeric_limits<float>::infinity();
  m.camera.source = "cli";
  m.lightIndex = 1;
  m.lightCount = 2;
  m.light.type = Light::Type::Directional;
  m.light.direction = {0.0f, -1.0f, 0.0f};
  m.light.name = "sun";
  m.technique = "planar-shadow";
  m.parameters = {{"plane", ""}, {"offset_factor", "-1"}, {"offset_units", "-4"}};
  m.aliasingRadius = 3;
  m.contactDistance = 0.125;
  m.stencilCounting = "closed";
  m.counts.background = 10;
  m.counts.counted = 1000;
  m.counts.correctLit = 900;
  m.counts.falseShadowAcne = 40;
  m.counts.falseLightContact = 60;
  m.counts.falseShadowAliasing = 7;
  m.visibilityMae = 0.1;
  m.visibilityRms = 0.3162;
  m.stencilChecked = true;
  m.stencilErrorHistogram = {{-2, 5}, {0, 990}, {1, 5}};
  m.stencilCountErrors = 10;
  m.stencilWrappedToZero = 3;
  m.stencilCountErrorsAtEdges = 8;
  m.stencilFill = StencilFill{64000, 1.0, 17};
  m.truthRays = 123456;
  m.failPercent = 5.0;
  m.failCountErrors = 20;
  return m;
}

TEST(Metrics, JsonRoundTrip) {
  const DiffMetrics m = sampleMetrics();
  const nlohmann::ordered_json json = toJson(m);
  const std::string text = json.dump(2);
  const DiffMetrics back = metricsFromJson(nlohmann::ordered_json::parse(text));
  EXPECT_EQ(toJson(back).dump(2), text);
  EXPECT_EQ(back.counts, m.counts);
  EXPECT_EQ(back.parameters, m.parameters);
  EXPECT_EQ(back.stencilErrorHistogram, m.stencilErrorHistogram);
  EXPECT_TRUE(std::isinf(back.camera.farPlane));
  EXPECT_EQ(back.failCountErrors, m.failCountErrors);
  EXPECT_EQ(back.stencilFill, m.stencilFill);
  EXPECT_EQ(back.stencilWrappedToZero, 3);
  EXPECT_EQ(back.stencilCountErrorsAtEdges, 8);
  // Member order is the documented one.
  EXPECT_EQ(json.begin().key(), "scene");
  EXPECT_EQ(json["camera"]["far"], "inf");
  EXPECT_EQ(json["counts"]["false_total"], 100);
  EXPECT_DOUBLE_EQ(json["counts"]["false_percent"].get<double>(), 10.0);
}

TEST(Metrics, NoStencilFillRoundTripsAsNull) {
  DiffMetrics m = sampleMetrics();
  m.stencilFill.reset();
  const nlohmann::ordered_json json = toJson(m);
  EXPECT_TRUE(json["stencil"]["fill"].is_null());
  EXPECT_FALSE(metricsFromJson(json).stencilFill);
}

TEST(Metrics, StencilFillFigures) {
  EXPECT_FALSE(stencilFillOf({}));
  const std::optional<StencilFill> fill = stencilFillOf({0, 3, 1, 0, 12, 0, 0, 0});
  ASSERT_TRUE(fill);
  EXPECT_EQ(fill->fragments, 16);
  EXPECT_DOUBLE_EQ(fill->perPixel, 2.0);  // 16 fragments over 8 pixels
  EXPECT_EQ(fill->maxPerPixel, 12u);
}

// Bands of powers of two: 1 | 2-3 | 4-7 | ... | 128 and more; 0 shows the image.
TEST(ReportImages, FillHeatMapBands) {
  const ImageRgba8 image{6, 1, std::vector<uint8_t>(6 * 4, 200)};
  const ImageRgba8 map = fillHeatMap({0, 1, 2, 3, 128, 100000}, image);
  auto rgb = [&](int x) {
    return std::array<uint8_t, 3>{map.rgba[size_t(4 * x)], map.rgba[size_t(4 * x + 1)], map.rgba[size_t(4 * x + 2)]};
  };
  const std::vector<LegendEntry> legend = fillLegend();
  ASSERT_EQ(legend.size(), 9u);
  auto bandColor = [&](size_t band) { return std::array<uint8_t, 3>{legend[band].r, legend[band].g, legend[band].b}; };
  EXPECT_EQ(rgb(0)[0], rgb(0)[1]) << "no fragment: grey";
  EXPECT_EQ(rgb(1), bandColor(0));
  EXPECT_EQ(rgb(2), bandColor(1));
  EXPECT_EQ(rgb(3), bandColor(1));
  EXPECT_EQ(rgb(4), bandColor(7));
  EXPECT_EQ(rgb(5), bandColor(7));
  EXPECT_EQ(legend[1].label, "2 to 3 fragments");
  EXPECT_EQ(legend[7].label, "128 or more fragments");
  EXPECT_NE(bandColor(0), bandColor(1));
}

TEST(Metrics, Verdict) {
  DiffMetrics m = sampleMetrics();  // 10 % false, 10 count errors
  m.failPercent = 10.0;
  EXPECT_TRUE(m.passed());
  m.failPercent = 9.9;
  EXPECT_FALSE(m.passed());
  m.failPercent = 100.0;
  m.failCountErrors = 9;
  EXPECT_FALSE(m.passed());
  m.failCountErrors.reset();
  EXPECT_TRUE(m.passed());
}

TEST(Sweep, ParsesRanges) {
  const ParameterRange r = parseParameterRange("offset_units=-8:0:5");
  EXPECT_EQ(r.key, "offset_units");
  EXPECT_EQ(r.steps(), 5);
  EXPECT_EQ(parameterText(r.value(0)), "-8");
  EXPECT_EQ(parameterText(r.value(1)), "-6");
  EXPECT_EQ(parameterText(r.value(4)), "0");
  EXPECT_EQ(parameterText(parseParameterRange("k=0:0.1:11").value(3)), "0.03");
  EXPECT_EQ(parameterText(0.25), "0.25");
  EXPECT_EQ(parameterText(1024.0), "1024");
  for (const char* bad : {"offset_units", "=1:2:3", "k=1:2", "k=1:2:3:4", "k=a:2:3", "k=1:2:1", "k=1:2:x", "k=1:1:3",
                          "k=1:inf:3", "k=1:2:3.5", "k=1,", "k=,2", "k=1,,2", "k=1,x", "k=1,2,1", "k=1,nan"}) {
    EXPECT_THROW(parseParameterRange(bad), std::invalid_argument) << bad;
  }
}

TEST(Sweep, ParsesValueLists) {
  const ParameterRange sizes = parseParameterRange("size=512,1024,2048,4096,8192");
  EXPECT_EQ(sizes.key, "size");
  EXPECT_EQ(sizes.values, (std::vector<double>{512, 1024, 2048, 4096, 8192}));
  // In the order given, not sorted.
  EXPECT_EQ(parseParameterRange("k=3,-1.5").values, (std::vector<double>{3, -1.5}));
  const auto grid = sweepGrid({sizes, parseParameterRange("b=0:1:2")});
  ASSERT_EQ(grid.size(), 10u);
  EXPECT_EQ(grid[2][0].second, 1024.0);
  EXPECT_EQ(grid[3][0].second, 1024.0);
  EXPECT_EQ(grid[3][1].second, 1.0);
}

TEST(Sweep, GridFirstRangeSlowest) {
  const auto grid = sweepGrid({parseParameterRange("a=0:1:2"), parseParameterRange("b=10:30:3")});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0][0].second, 0.0);
  EXPECT_EQ(grid[0][1].second, 10.0);
  EXPECT_EQ(grid[2][1].second, 30.0);
  EXPECT_EQ(grid[3][0].second, 1.0);
  EXPECT_EQ(grid[3][1].second, 10.0);
  EXPECT_THROW(sweepGrid({parseParameterRange("a=0:1:200"), parseParameterRange("b=0:1:200")}), std::invalid_argument);
}

TEST(Sweep, BestPointAndFiles) {
  Sweep sweep;
  sweep.ranges = {parseParameterRange("offset_units=-4:0:3")};
  for (int i = 0; i < 3; ++i) {
    SweepPoint point;
    point.values = {{"offset_units", sweep.ranges[0].value(i)}};
    point.metrics = sampleMetrics();
    point.metrics.counts.falseShadowAcne = i == 1 ? 5 : 50;  // the middle one is best
    sweep.points.push_back(point);
  }
  sweep.best = bestPoint(sweep.points);
  EXPECT_EQ(sweep.best, 1u);
  const std::string csv = sweepCsv(sweep);
  EXPECT_EQ(csv.substr(0, csv.find(',')), "offset_units");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find("\n-2,1000,"), std::string::npos);
  const auto json = sweepJson(sweep);
  EXPECT_EQ(json["best"]["index"], 1);
  EXPECT_EQ(json["best"]["values"]["offset_units"], -2.0);
  EXPECT_EQ(json["points"].size(), 3u);
}

TEST(Images, Base64KnownVectors) {
  auto b = [](const std::string& s) { return base64(std::vector<unsigned char>(s.begin(), s.end())); };
  // RFC 4648 §10.
  EXPECT_EQ(b(""), "");
  EXPECT_EQ(b("f"), "Zg==");
  EXPECT_EQ(b("fo"), "Zm8=");
  EXPECT_EQ(b("foo"), "Zm9v");
  EXPECT_EQ(b("foob"), "Zm9vYg==");
  EXPECT_EQ(b("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b("foobar"), "Zm9vYmFy");
}

TEST(Images, PngInMemoryDecodesToTheSamePixels) {
  ImageRgba8 image{5, 3, {}};
  for (int i = 0; i < 15; ++i) {
    for (int c = 0; c < 3; ++c) image.rgba.push_back(uint8_t(i * 17 + c * 40));
    image.rgba.push_back(255);
  }
  const std::vector<unsigned char> png = encodePng(image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "shadowlab-test-report-memory.png";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  const ImageFloat back = readImageFloat(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  ASSERT_EQ(back.channels, 4);
  for (size_t i = 0; i < image.rgba.size(); ++i) EXPECT_EQ(std::lround(back.data[i] * 255.0f), image.rgba[i]) << i;
}

TEST(Images, WorstTilesMostFirst) {
  Classification c;
  c.width = 8;
  c.height = 4;
  c.pixelClass.assign(32, PixelClass::CorrectLit);
  c.nearBoundary.assign(32, 0);
  c.pixelClass[5] = c.pixelClass[6] = PixelClass::FalseShadowAcne;  // tile (4, 0): 2
  c.pixelClass[8 * 3] = PixelClass::FalseLightOther;                 // tile (0, 0): 1
  const std::vector<Tile> tiles = worstTiles(c, 4, 3);
  ASSERT_EQ(tiles.size(), 2u);
  EXPECT_EQ(tiles[0].x, 4);
  EXPECT_EQ(tiles[0].falsePixels, 2);
  EXPECT_EQ(tiles[1].x, 0);
  const ImageRgba8 crop = cropEnlarged(ImageRgba8{8, 4, std::vector<uint8_t>(128, 9)}, tiles[0], 3);
  EXPECT_EQ(crop.width, 12);
  EXPECT_EQ(crop.height, 12);
}

}  // namespace
}  // namespace sl::report
