#include "pipeline/report/html_report.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "pipeline/errors.h"
#include "pipeline/report/report_images.h"

namespace sl::report {

namespace fs = std::filesystem;

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// ---- Page pieces -------------------------------------------------------------------

constexpr const char* kStyle = R"(
body { font: 15px/1.45 system-ui, sans-serif; margin: 24px; color: #1d1f23; background: #f6f7f9; }
h1 { font-size: 22px; margin: 0 0 4px; } h2 { font-size: 18px; margin: 28px 0 8px; }
p.sub { color: #555; margin: 0 0 16px; }
.grid { display: flex; flex-wrap: wrap; gap: 16px; }
figure { margin: 0; background: #fff; padding: 8px; border: 1px solid #dde; border-radius: 4px; }
figure img { display: block; max-width: 560px; width: 100%; image-rendering: pixelated; }
figcaption { font-size: 13px; color: #444; margin-top: 4px; }
.legend { list-style: none; padding: 0; margin: 6px 0 0; font-size: 13px; }
.legend li { display: flex; align-items: center; gap: 6px; margin: 2px 0; }
.swatch { width: 14px; height: 14px; border: 1px solid #0003; display: inline-block; }
table { border-collapse: collapse; background: #fff; font-size: 14px; }
td, th { border: 1px solid #dde; padding: 4px 10px; text-align: left; vertical-align: top; }
th { background: #eef0f4; }
.crop { display: flex; gap: 6px; }
.crop img { max-width: none; width: auto; }
.verdict-pass { color: #17702f; font-weight: 600; } .verdict-fail { color: #b3261e; font-weight: 600; }
.chart { background: #fff; border: 1px solid #dde; padding: 8px; max-width: 1100px; }
)";

std::string pageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + escapeHtml(title) +
         "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
}

// The last element of every page: once loaded, it logs one console line
// that tools/check_report.sh looks for: "shadowlab report: ok ..." when every
// image decoded, "shadowlab report: error ..." otherwise.
constexpr const char* kPageEnd = R"(<script>
window.addEventListener('load', () => {
  const images = Array.from(document.images);
  const broken = images.filter(img => !img.complete || img.naturalWidth === 0).length;
  if (broken) console.error('shadowlab report: error: ' + broken + ' of ' + images.length + ' images did not decode');
  else console.log('shadowlab report: ok: ' + images.length + ' images decoded');
});
</script>
</body>
</html>
)";

std::string figure(const ImageRgba8& image, const std::string& caption, const std::string& extra = {}) {
  return fmt::format("<figure><img alt=\"{0}\" width=\"{1}\" height=\"{2}\" src=\"{3}\"><figcaption>{0}</figcaption>{4}</figure>\n",
                     escapeHtml(caption), image.width, image.height, pngDataUri(image), extra);
}

std::string legend(const std::vector<LegendEntry>& entries) {
  std::string html = "<ul class=\"legend\">";
  for (const LegendEntry& e : entries)
    html += fmt::format("<li><span class=\"swatch\" style=\"background: rgb({},{},{})\"></span>{}</li>", e.r, e.g, e.b,
                        escapeHtml(e.label));
  return html + "</ul>";
}

std::string metricsTableHtml(const DiffMetrics& metrics) {
  std::string html = "<table id=\"metrics\">\n<tr><th>figure</th><th>value</th></tr>\n";
  for (const auto& [label, value] : metricsTable(metrics)) {
    const bool verdict = label == "verdict";
    const std::string cls = verdict ? (metrics.passed() ? " class=\"verdict-pass\"" : " class=\"verdict-fail\"") : "";
    html += fmt::format("<tr><td>{}</td><td{}>{}</td></tr>\n", escapeHtml(label), cls, escapeHtml(value));
  }
  return html + "</table>\n";
}

// The worst tiles: technique, truth and error map side by side, enlarged.
std::string cropsHtml(const DiffView& view, const ImageRgba8& errors) {
  const Classification& c = view.classification;
  const int tileSize = std::clamp(std::min(c.width, c.height) / 8, 8, 64);
  const int scale = std::max(1, 160 / tileSize);
  const std::vector<Tile> tiles = worstTiles(c, tileSize, 3);
  if (tiles.empty()) return "<p>No false pixel: nothing to enlarge.</p>\n";
  std::string html = "<div class=\"grid\">\n";
  for (const Tile& tile : tiles) {
    html += "<figure><div class=\"crop\">";
    for (const ImageRgba8* image : {&view.technique, &view.truth, &errors}) {
      const ImageRgba8 crop = cropEnlarged(*image, tile, scale);
      html += fmt::format("<img alt=\"crop\" width=\"{}\" height=\"{}\" src=\"{}\">", crop.width, crop.height,
                          pngDataUri(crop));
    }
    html += fmt::format(
        "</div><figcaption>pixels x {}..{}, y {}..{}: {} false (technique, truth, errors; {}x)</figcaption></figure>\n",
        tile.x, tile.x + tile.width - 1, tile.y, tile.y + tile.height - 1, tile.falsePixels, scale);
  }
  return html + "</div>\n";
}

// The stencil check's figures beyond the metrics table: where the count
// errors lie, the first of them (those away from count edges first), and
// the pixels that an 8-bit stencil cannot get right (classify.h).
std::string stencilSectionHtml(const Classification& c) {
  std::string html = fmt::format(
      "<h2>Stencil</h2>\n<p id=\"stencil-errors\">{} count errors: {} at a count edge (the true count changes "
      "within the aliasing radius, or the pixel is next to another triangle: a volume face or a triangle's edge "
      "grazes it), {} elsewhere.</p>\n",
      c.stencilCountErrors, c.stencilCountErrorsAtEdges, c.stencilCountErrors - c.stencilCountErrorsAtEdges);
  std::vector<StencilError> listed = c.stencilErrors;
  std::stable_sort(listed.begin(), listed.end(),
                   [](const StencilError& a, const StencilError& b) { return !a.atCountEdge && b.atCountEdge; });
  constexpr size_t kListed = 50;
  if (!listed.empty()) {
    html += fmt::format("<table id=\"stencil-error-list\">\n<tr><th>x</th><th>y</th><th>stencil</th><th>expected</th>"
                        "<th>at a count edge</th></tr>\n");
    for (size_t i = 0; i < std::min(listed.size(), kListed); ++i) {
      const StencilError& e = listed[i];
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", e.pixel % size_t(c.width),
                          e.pixel / size_t(c.width), e.stencil, e.expected, e.atCountEdge ? "yes" : "no");
    }
    html += "</table>\n";
    if (listed.size() > kListed) html += fmt::format("<p>... and {} more.</p>\n", listed.size() - kListed);
  }
  html += fmt::format(
      "<p id=\"stencil-wrapped\">{} pixels hold a true count that is a nonzero multiple of 256: "
      "no 8-bit stencil tells them from 0.</p>\n",
      c.stencilWrappedToZero);
  return html;
}

// Text for a <script> element: "</" cannot close it early.
std::string scriptSafe(std::string text) {
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  return text;
}

}  // namespace

// ---- Diff ----------------------------------------------------------------------

std::string diffSection(const DiffView& view) {
  const DiffMetrics& m = view.metrics;
  const ImageRgba8 errors = errorMap(view.classification, view.technique);
  const ImageRgba8 causes = causeMap(view.classification, view.technique);
  std::string html;
  html += fmt::format("<p class=\"sub\">{} on {}, {} x {}, judged for light {} ({}): {} false pixels of {} judged "
                      "({:.3f} %), <span class=\"{}\">{}</span>.</p>\n",
                      escapeHtml(m.technique), escapeHtml(m.scene), m.width, m.height, m.lightIndex,
                      lightTypeName(m.light.type), m.counts.falseTotal(), m.counts.counted, m.counts.falsePercent(),
                      m.passed() ? "verdict-pass" : "verdict-fail", m.passed() ? "pass" : "FAIL");
  html += "<h2>Images</h2>\n<div class=\"grid\">\n";
  html += figure(view.technique, "technique: " + m.technique);
  html += figure(view.truth, "ground truth: the same surfaces shaded with Embree's visibility");
  html += "</div>\n<h2>Errors</h2>\n<div class=\"grid\">\n";
  html += figure(errors, "error class", legend(classLegend()));
  html += figure(causes, "cause of each false pixel", legend(causeLegend()));
  html += "</div>\n";
  if (m.stencilFill && view.stencilFill.size() == view.technique.rgba.size() / 4) {
    // The lecture's overdraw: where the volumes' faces pile up.
    html += "<h2>Stencil fill</h2>\n<div class=\"grid\">\n";
    html += figure(fillHeatMap(view.stencilFill, view.technique),
                   fmt::format("stencil fragments per pixel, every light: {} in all, {:.3f} per pixel on average, {} "
                               "at most",
                               m.stencilFill->fragments, m.stencilFill->perPixel, m.stencilFill->maxPerPixel),
                   legend(fillLegend()));
    html += "</div>\n";
  }
  if (m.reflection && view.reflectionError.size() == view.technique.rgba.size() / 4) {
    const ReflectionError& r = *m.reflection;
    html += "<h2>Reflections</h2>\n<div class=\"grid\">\n";
    html += figure(view.reflection, "what the mirror pixels reflect: technique");
    html += figure(view.truthReflection, "what they reflect: Embree's mirror rays, shaded the same way");
    html += figure(reflectionErrorMap(view.reflectionError, r.threshold, view.technique),
                   fmt::format("largest channel error per mirror pixel: RMS {:.5f}, MAE {:.5f}, {:.3f} % of {} "
                               "mirror pixels off by more than {:g}",
                               r.rms, r.mae, r.overPercent(), r.mirrorPixels, r.threshold),
                   legend(reflectionLegend()));
    html += "</div>\n";
  }
  html += "<h2>Worst regions</h2>\n" + cropsHtml(view, errors);
  html += "<h2>Metrics</h2>\n" + metricsTableHtml(m);
  if (view.classification.stencilChecked) html += stencilSectionHtml(view.classification);
  return html;
}

std::string diffPage(const DiffView& view) {
  const std::string title = "shadowlab diff: " + view.metrics.technique;
  return pageStart(title) + "<h1>" + escapeHtml(title) + "</h1>\n" + diffSection(view) + kPageEnd;
}

// ---- Sweep ---------------------------------------------------------------------

std::string sweepPage(const Sweep& sweep, const DiffView& best, const std::string& chartJs) {
  using Json = nlohmann::ordered_json;
  // The chart's data: one label per grid point, one series per error class.
  Json labels = Json::array();
  for (const SweepPoint& point : sweep.points) {
    std::string label;
    for (const auto& [key, value] : point.values) {
      if (!label.empty()) label += ' ';
      if (sweep.ranges.size() > 1) label += key + "=";
      label += parameterText(value);
    }
    labels.push_back(label);
  }
  struct Series {
    const char* name;
    const char* color;
    int64_t (*figure)(const ClassCounts&);
  };
  const Series series[] = {
      {"false shadow: acne", "#e61e1e", [](const ClassCounts& c) { return c.falseShadowAcne; }},
      {"false shadow: other", "#ffa000", [](const ClassCounts& c) { return c.falseShadowOther; }},
      {"false light: contact (peter-panning)", "#1e6eff", [](const ClassCounts& c) { return c.falseLightContact; }},
      {"false light: other", "#00b4aa", [](const ClassCounts& c) { return c.falseLightOther; }},
      {"aliasing", "#c8b400", [](const ClassCounts& c) { return c.aliasing(); }},
      {"bias / algorithm", "#aa3cdc", [](const ClassCounts& c) { return c.bias(); }},
      {"total false", "#222222", [](const ClassCounts& c) { return c.falseTotal(); }},
  };
  Json datasets = Json::array();
  for (const Series& s : series) {
    Json values = Json::array();
    for (const SweepPoint& point : sweep.points) values.push_back(s.figure(point.metrics.counts));
    datasets.push_back(Json{{"label", s.name}, {"data", values}, {"borderColor", s.color},
                            {"backgroundColor", s.color}, {"tension", 0}, {"pointRadius", 3}});
  }
  std::string axis;
  for (const ParameterRange& r : sweep.ranges) axis += (axis.empty() ? "" : ", ") + r.key;
  const Json chartData{{"labels", labels}, {"datasets", datasets}, {"axis", axis}};

  const SweepPoint& bestPoint = sweep.points.at(sweep.best);
  std::string bestText;
  for (const auto& [key, value] : bestPoint.values) bestText += (bestText.empty() ? "" : ", ") + key + "=" + parameterText(value);

  const std::string title = "shadowlab sweep: " + best.metrics.technique + " over " + axis;
  std::string html = pageStart(title);
  html += "<h1>" + escapeHtml(title) + "</h1>\n";
  html += fmt::format("<p class=\"sub\">{} grid points. Least total error at <b id=\"best\">{}</b>: {} false pixels "
                      "({:.3f} %).</p>\n",
                      sweep.points.size(), escapeHtml(bestText), bestPoint.metrics.counts.falseTotal(),
                      bestPoint.metrics.counts.falsePercent());
  html += "<h2>False pixels against the parameter</h2>\n<div class=\"chart\"><canvas id=\"sweep-chart\" width=\"1100\" "
          "height=\"460\"></canvas></div>\n";
  html += "<script>\n" + scriptSafe(chartJs) + "\n</script>\n";
  html += "<script>\nconst sweepData = " + scriptSafe(chartData.dump()) + ";\n";
  html += R"(new Chart(document.getElementById('sweep-chart'), {
  type: 'line',
  data: { labels: sweepData.labels, datasets: sweepData.datasets },
  options: {
    animation: false, responsive: false,
    plugins: { title: { display: true, text: 'false pixels per error class' } },
    scales: { x: { title: { display: true, text: sweepData.axis } },
              y: { beginAtZero: true, title: { display: true, text: 'pixels' } } }
  }
});
console.log('shadowlab report: ok: chart drawn');
</script>
)";
  html += "<h2>Every grid point</h2>\n<table id=\"grid\">\n<tr><th>" + escapeHtml(axis) +
          "</th><th>acne</th><th>other false shadow</th><th>contact false light</th><th>other false light</th>"
          "<th>aliasing</th><th>bias / algorithm</th><th>total</th><th>%</th><th>MAE</th></tr>\n";
  for (size_t i = 0; i < sweep.points.size(); ++i) {
    const ClassCounts& c = sweep.points[i].metrics.counts;
    html += fmt::format("<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                        "<td>{:.3f}</td><td>{:.5f}</td></tr>\n",
                        i == sweep.best ? " style=\"font-weight: 600\"" : "", escapeHtml(labels[i].get<std::string>()),
                        c.falseShadowAcne, c.falseShadowOther, c.falseLightContact, c.falseLightOther, c.aliasing(),
                        c.bias(), c.falseTotal(), c.falsePercent(), sweep.points[i].metrics.visibilityMae);
  }
  html += "</table>\n";
  html += "<h2>The best point: " + escapeHtml(bestText) + "</h2>\n" + diffSection(best);
  return html + kPageEnd;
}

// ---- Compare -------------------------------------------------------------------

std::string comparePage(const std::vector<DiffView>& views) {
  const DiffMetrics& first = views.at(0).metrics;
  const std::string title = fmt::format("shadowlab compare: {} techniques", views.size());
  std::string html = pageStart(title) + "<h1>" + escapeHtml(title) + "</h1>\n";
  html += fmt::format("<p class=\"sub\">{}, {} x {}, judged for light {} ({}) of {}; the least of each column is in "
                      "bold.</p>\n",
                      escapeHtml(first.scene), first.width, first.height, first.lightIndex,
                      lightTypeName(first.light.type), first.lightCount);

  // Step 1: the table, the least of each column in bold.
  const std::vector<ComparisonFigure> header = comparisonFigures(first);
  std::vector<double> least(header.size(), std::numeric_limits<double>::infinity());
  for (const DiffView& view : views) {
    const std::vector<ComparisonFigure> figures = comparisonFigures(view.metrics);
    for (size_t i = 0; i < figures.size(); ++i) least[i] = std::min(least[i], figures[i].value);
  }
  html += "<h2>Figures</h2>\n<table id=\"compare\">\n<tr><th>technique</th><th>parameters</th>";
  for (const ComparisonFigure& f : header) html += "<th>" + escapeHtml(f.label) + "</th>";
  html += "</tr>\n";
  for (const DiffView& view : views) {
    std::string parameters;
    for (const auto& [key, value] : view.metrics.parameters)
      if (!value.empty()) parameters += (parameters.empty() ? "" : ", ") + key + "=" + value;
    html += "<tr><td>" + escapeHtml(view.metrics.technique) + "</td><td>" + escapeHtml(parameters) + "</td>";
    const std::vector<ComparisonFigure> figures = comparisonFigures(view.metrics);
    for (size_t i = 0; i < figures.size(); ++i)
      html += fmt::format("<td{}>{:.{}f}</td>", figures[i].value == least[i] ? " style=\"font-weight: 600\"" : "",
                          figures[i].value, figures[i].decimals);
    html += "</tr>\n";
  }
  html += "</table>\n";

  // Step 2: the pictures, one row per technique, the error maps' legend once.
  html += "<h2>Error map colours</h2>\n" + legend(classLegend()) + "\n";
  html += "<h2>Ground truth</h2>\n<div class=\"grid\">\n" +
          figure(views[0].truth, "ground truth: the surfaces of " + first.technique + " shaded with Embree's visibility") +
          "</div>\n";
  for (const DiffView& view : views) {
    html += "<h2>" + escapeHtml(view.metrics.technique) + "</h2>\n<div class=\"grid\">\n";
    html += figure(view.technique, "technique: " + view.metrics.technique);
    html += figure(errorMap(view.classification, view.technique),
                   fmt::format("error class: {} false pixels ({:.3f} %)", view.metrics.counts.falseTotal(),
                               view.metrics.counts.falsePercent()));
    html += "</div>\n";
  }
  return html + kPageEnd;
}

// ---- Chart.js ------------------------------------------------------------------

fs::path chartJsPath() {
  if (const char* path = std::getenv("SHADOWLAB_CHARTJS"); path && *path) return path;
  return "/usr/share/javascript/chart.js/chart.min.js";
}

std::string readChartJs() {
  const fs::path path = chartJsPath();
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || text.str().empty())
    throw InputError("cannot read Chart.js at " + path.string() + " (install the Debian package libjs-chart.js)");
  return text.str();
}

// ---- Atomic text files -----------------------------------------------------------


}  // namespace sl::report
