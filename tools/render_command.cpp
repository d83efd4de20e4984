// shadowlab render: one technique, one frame, an image and optional AOVs.
// shadowlab techniques: every technique with its parameters and defaults.
#include <cstdio>
#include <iostream>
#include <map>

#include <fmt/core.h>

#include "pipeline/image_io.h"
#include "tools/cli_common.h"
#include "tools/commands.h"

namespace sl::cli {

namespace {

struct RenderFlags {
  ViewFlags view;
  std::string technique = "unshadowed";
  std::vector<std::string> sets;
  std::string out;
  std::string aov;
  std::string debugPixel;  // "X,Y"
};

ImageFloat vec4Image(const Frame& frame, const std::vector<glm::vec4>& plane, std::vector<std::string> names) {
  ImageFloat image{frame.width, frame.height, 4, std::vector<float>(plane.size() * 4), std::move(names)};
  for (size_t p = 0; p < plane.size(); ++p)
    for (int c = 0; c < 4; ++c) image.data[4 * p + size_t(c)] = plane[p][c];
  return image;
}

// The AOVs of a frame, by name; each knows its file extension.
const std::map<std::string, std::string>& aovExtensions() {
  static const std::map<std::string, std::string> kinds = {
      {"depth", ".exr"}, {"stencil", ".png"}, {"shadow", ".exr"}, {"position", ".exr"}, {"normal", ".exr"}};
  return kinds;
}

void writeAov(const std::string& name, const std::filesystem::path& path, const Frame& frame) {
  if (name == "depth") {
    writeExr(path, ImageFloat{frame.width, frame.height, 1, frame.depth, {"Z"}});
  } else if (name == "stencil") {
    // The raw stencil value in R, G and B, opaque alpha.
    ImageRgba8 image{frame.width, frame.height, std::vector<uint8_t>(frame.stencil.size() * 4, 255)};
    for (size_t p = 0; p < frame.stencil.size(); ++p)
      for (int c = 0; c < 3; ++c) image.rgba[4 * p + size_t(c)] = frame.stencil[p];
    writePng(path, image);
  } else if (name == "shadow") {
    writeExr(path,
             ImageFloat{frame.width, frame.height, frame.lightCount, frame.visibility, lightChannelNames(frame.lightCount)});
  } else if (name == "position") {
    writeExr(path, vec4Image(frame, frame.position, {"R", "G", "B", "A"}));
  } else if (name == "normal") {
    writeExr(path, vec4Image(frame, frame.normal, {"R", "G", "B", "A"}));
  }
}

// "--aov depth=a.exr,stencil=b.png" into (name, path) pairs, checked.
std::vector<std::pair<std::string, std::filesystem::path>> parseAovs(const std::string& text) {
  std::vector<std::pair<std::string, std::filesystem::path>> aovs;
  size_t start = 0;
  while (start < text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = text.substr(start, comma - start);
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw UsageError("--aov '" + item + "' is not NAME=FILE");
    }
    const std::string name = item.substr(0, eq);
    if (!aovExtensions().count(name)) {
      throw UsageError("--aov: unknown AOV '" + name + "' (depth, stencil, shadow, position, normal)");
    }
    aovs.emplace_back(name, item.substr(eq + 1));
    start = comma + 1;
  }
  return aovs;
}

// "X,Y" within the image, as integers.
std::pair<int, int> parsePixel(const std::string& text, int width, int height) {
  int x = -1, y = -1;
  char comma = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &x, &comma, &y, &extra) != 3 || comma != ',' || x < 0 || y < 0 ||
      x >= width || y >= height) {
    throw UsageError("--debug-pixel '" + text + "' is not X,Y inside the " + std::to_string(width) + "x" +
                     std::to_string(height) + " image");
  }
  return {x, y};
}

int runRender(const RenderFlags& flags) {
  const Technique* technique = findTechnique(flags.technique);
  if (!technique) throw UsageError("unknown technique '" + flags.technique + "' (see 'shadowlab techniques')");
  const ParameterSet parameters = technique->parse(flags.sets);

  // Every output is checked before anything is rendered or written.
  const std::vector<std::filesystem::path> inputs = sceneInputs(flags.view);
  const auto aovs = parseAovs(flags.aov);
  checkOutputPath(flags.out, {".png", ".exr"}, inputs, "--out");
  std::vector<std::filesystem::path> taken = inputs;
  taken.push_back(flags.out);
  for (const auto& [name, path] : aovs) {
    checkOutputPath(path, {aovExtensions().at(name)}, taken, "--aov " + name);
    taken.push_back(path);
  }

  Scene scene = loadScene(flags.view);
  technique->prepareScene(scene, parameters);
  const FrameRequest request = makeRequest(scene, flags.view);
  for (const auto& aov : aovs) {
    if (aov.first == "shadow" && request.lights.empty()) throw UsageError("--aov shadow: the scene has no light");
  }
  raster::RasterConfig config{flags.view.threads, raster::kDefaultTileSize};
  if (!flags.debugPixel.empty()) {
    const auto [x, y] = parsePixel(flags.debugPixel, request.width, request.height);
    config.debugPixelX = x;
    config.debugPixelY = y;
  }
  RenderContext context(config);
  const Frame frame = technique->render(context, request, parameters);

  const std::filesystem::path out(flags.out);
  std::string extension = out.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".png") {
    writePng(out, srgbImage(frame.color, frame.width, frame.height));
  } else {
    writeExr(out, vec4Image(frame, frame.color, {"R", "G", "B", "A"}));
  }
  for (const auto& [name, path] : aovs) writeAov(name, path, frame);
  printSceneNotes(scene);
  for (const std::string& line : context.rasterizer.debugLog()) std::cerr << "shadowlab: debug: " << line << "\n";
  return 0;
}

}  // namespace

Run addRenderCommand(CLI::App& app) {
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* command = app.add_subcommand("render", "render one frame of a scene with a technique");
  addViewFlags(*command, flags->view);
  command->add_option("--technique", flags->technique, "technique name (see 'shadowlab techniques')")->capture_default_str();
  command->add_option("--set", flags->sets, "technique parameter KEY=VALUE (repeatable)")->allow_extra_args(false);
  command->add_option("--out", flags->out, "output image: .png (8-bit sRGB) or .exr (linear float)")->required();
  command->add_option("--debug-pixel", flags->debugPixel,
                      "X,Y: print that pixel's path through coverage, stencil and depth in every pass");
  command->add_option("--aov", flags->aov,
                      "extra outputs NAME=FILE,...: depth=.exr stencil=.png shadow=.exr position=.exr normal=.exr");
  return [command, flags] { return command->parsed() ? runRender(*flags) : -1; };
}

Run addTechniquesCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("techniques", "list every technique with its parameters and defaults");
  return [command] {
    if (!command->parsed()) return -1;
    for (const auto& technique : techniqueRegistry()) {
      std::cout << technique->name() << "\n    " << technique->summary() << "\n";
      for (const TechniqueParameter& p : technique->parameters()) {
        std::cout << fmt::format("    --set {}=<{}>  default: {}\n        {}\n", p.name, p.units,
                                 p.defaultValue.empty() ? "(none)" : p.defaultValue, p.description);
      }
    }
    return 0;
  };
}

}  // namespace sl::cli
