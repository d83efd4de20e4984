// The report pages: one self-contained HTML file that a person opens in any
// browser, offline. Images are PNG data URIs; the sweep's chart is drawn by
// Chart.js (Debian package libjs-chart.js), whose file is read when the page
// is written and inlined in a <script> element. Nothing is fetched.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/image_io.h"
#include "pipeline/report/classify.h"
#include "pipeline/report/metrics.h"
#include "pipeline/report/sweep.h"

namespace sl::report {

// What one diff shows.
struct DiffView {
  DiffMetrics metrics;
  ImageRgba8 technique, truth;  // the technique's frame; the same G-buffer shaded with the truth's visibility
  Classification classification;
  std::vector<uint32_t> stencilFill;  // Frame::stencilFill; empty without stencil passes
  // Reflection techniques: what the mirror pixels reflect in the technique
  // and in the truth, and the error per pixel (reflection_error.h); empty
  // otherwise.
  ImageRgba8 reflection, truthReflection;
  std::vector<float> reflectionError;
};

// The body of a diff: images, error maps with legends, the worst tiles
// enlarged, the metrics table (also the lower half of the sweep page).
std::string diffSection(const DiffView& view);
// A whole page: DIR/index.html of `shadowlab diff`.
std::string diffPage(const DiffView& view);
// The sweep page: a line chart of every error class against the grid, the
// best point, and that point's diff section. chartJs is the library's source.
std::string sweepPage(const Sweep& sweep, const DiffView& best, const std::string& chartJs);

// The comparison page: one technique per row of a table of its figures
// (comparisonFigures), then each technique's image beside its error map.
// Every view is of the same scene, view and judged light.
std::string comparePage(const std::vector<DiffView>& views);

// Where Debian's libjs-chart.js puts the UMD build; SHADOWLAB_CHARTJS
// overrides it.
std::filesystem::path chartJsPath();
// The file's text; throws InputError naming the path and the package when it
// cannot be read.
std::string readChartJs();

// &, <, >, " and ' as entities.
std::string escapeHtml(const std::string& text);


}  // namespace sl::report
