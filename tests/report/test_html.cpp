// The pages: written whole, self-contained (no http:// or https:// source or
// link), and holding the metrics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "pipeline/report/html_report.h"
#include "pipeline/report/report_images.h"
#include "report_test_util.h"

namespace sl::report {
namespace {

namespace fs = std::filesystem;

DiffView sampleView() {
  const Frame frame = test::makeFrame(32, 16, [](int x, int) { return x < 12; });
  const truth::TruthFrame truth = test::makeTruth(32, 16, [](int x, int) { return x < 10; });
  DiffView view;
  view.classification = classify(frame, truth, test::downLight(), ClassifyOptions{});
  view.metrics.scene = "test <scene>";
  view.metrics.width = 32;
  view.metrics.height = 16;
  view.metrics.technique = "planar-shadow";
  view.metrics.parameters = {{"offset_units", "-4"}};
  view.metrics.lightCount = 1;
  setFigures(view.metrics, view.classification);
  view.technique = srgbImage(frame.color, 32, 16);
  view.truth = view.technique;
  return view;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every src= or href= that points at the network.
bool fetchesFromNetwork(const std::string& html) {
  static const std::regex remote(R"((src|href)\s*=\s*["']?\s*(https?:)?//)", std::regex::icase);
  return std::regex_search(html, remote);
}

class HtmlReport : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("shadowlab-test-html-" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path folder_;
};

TEST_F(HtmlReport, DiffPageIsSelfContainedAndHoldsTheMetrics) {
  const DiffView view = sampleView();
  EXPECT_EQ(view.classification.counts.falseShadowAcne, 2 * 16);
  writeTextFile(folder_ / "index.html", diffPage(view));
  const std::string html = readText(folder_ / "index.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_FALSE(fetchesFromNetwork(html));
  EXPECT_NE(html.find("src=\"data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("test &lt;scene&gt;"), std::string::npos);  // escaped
  EXPECT_NE(html.find("false shadow: self-shadowing acne"), std::string::npos);
  EXPECT_NE(html.find("<td>32 (6.250 %)</td>"), std::string::npos);  // 32 of 512 pixels
  EXPECT_NE(html.find("offset_units=-4"), std::string::npos);
  // Only the page is in the folder: no temporary left.
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder_)) ++files;
  EXPECT_EQ(files, 1u);
}

// A technique with stencil passes gets the fill heat map and its figures;
// one without gets neither.
TEST_F(HtmlReport, DiffPageShowsTheStencilFill) {
  DiffView view = sampleView();
  EXPECT_EQ(diffPage(view).find("Stencil fill"), std::string::npos);
  view.stencilFill.assign(32 * 16, 2);
  view.stencilFill[5] = 9;
  view.metrics.stencilFill = stencilFillOf(view.stencilFill);
  const std::string html = diffPage(view);
  EXPECT_NE(html.find("<h2>Stencil fill</h2>"), std::string::npos);
  EXPECT_NE(html.find("1031 in all, 2.014 per pixel on average, 9 at most"), std::string::npos);
  EXPECT_NE(html.find("8 to 15 fragments"), std::string::npos);
  EXPECT_NE(html.find("<td>2.014 / 9</td>"), std::string::npos);
}

// A stencil check shows the pixels whose true count an 8-bit stencil
// reads as 0; without one the section is left out.
TEST_F(HtmlReport, DiffPageShowsStencilCountsThatWrapToZero) {
  DiffView view = sampleView();
  EXPECT_EQ(diffSection(view).find("id=\"stencil-wrapped\""), std::string::npos);
  view.classification.stencilChecked = true;
  view.classification.stencilWrappedToZero = 37;
  view.classification.stencilCountErrors = 2;
  view.classification.stencilCountErrorsAtEdges = 1;
  view.classification.stencilErrors = {{33, 2, 1, true}, {40, 3, 1, false}};
  const std::string html = diffSection(view);
  EXPECT_NE(html.find("2 count errors: 1 at a count edge"), std::string::npos);
  // Listed away from edges first: (8, 1) before (1, 1) (the view is 32 wide).
  EXPECT_LT(html.find("<tr><td>8</td><td>1</td><td>3</td><td>1</td><td>no</td></tr>"),
            html.find("<tr><td>1</td><td>1</td><td>2</td><td>1</td><td>yes</td></tr>"));
  EXPECT_NE(html.find("<tr><td>1</td><td>1</td><td>2</td><td>1</td><td>yes</td></tr>"), std::string::npos);
  EXPECT_NE(diffSection(view).find("<p id=\"stencil-wrapped\">37 pixels hold a true count that is a nonzero "
                                   "multiple of 256: no 8-bit stencil tells them from 0.</p>"),
            std::string::npos);
}

TEST_F(HtmlReport, SweepPageInlinesChartJs) {
  Sweep sweep;
  sweep.ranges = {parseParameterRange("offset_units=-4:0:2")};
  const DiffView view = sampleView();
  sweep.points = {{{{"offset_units", -4.0}}, view.metrics}, {{{"offset_units", 0.0}}, view.metrics}};
  const std::string fakeChart = "/* stand-in for Chart.js, see https://www.chartjs.org */ window.Chart = function(){};";
  const std::string html = sweepPage(sweep, view, fakeChart);
  EXPECT_NE(html.find(fakeChart), std::string::npos);
  EXPECT_NE(html.find("new Chart("), std::string::npos);
  EXPECT_NE(html.find("\"labels\":[\"-4\",\"0\"]"), std::string::npos);
  EXPECT_FALSE(fetchesFromNetwork(html));
  EXPECT_NE(html.find("id=\"best\">offset_units=-4<"), std::string::npos);
}

TEST_F(HtmlReport, ScriptTextCannotCloseTheElement) {
  Sweep sweep;
  sweep.ranges = {parseParameterRange("k=0:1:2")};
  const DiffView view = sampleView();
  sweep.points = {{{{"k", 0.0}}, view.metrics}, {{{"k", 1.0}}, view.metrics}};
  const std::string html = sweepPage(sweep, view, "var s = '</script><b>';");
  EXPECT_EQ(html.find("'</script>"), std::string::npos);
  EXPECT_NE(html.find("'<\\/script>"), std::string::npos);
}

TEST(ChartJs, MissingFileIsAClearError) {
  ::setenv("SHADOWLAB_CHARTJS", "/nonexistent/chart.min.js", 1);
  try {
    readChartJs();
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("libjs-chart.js"), std::string::npos);
  }
  ::unsetenv("SHADOWLAB_CHARTJS");
}

TEST(HtmlEscape, Entities) { EXPECT_EQ(escapeHtml("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"); }

}  // namespace
}  // namespace sl::report
