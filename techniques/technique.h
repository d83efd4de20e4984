// The interface every technique implements, the parameter set it reads, and
// the registry that the command line lists.
//
// A technique renders one Frame of a scene for a camera and a list of lights:
// its own passes on the project's rasterizer, then the shared deferred
// shading (pipeline/passes.h). It reports per-pixel light visibility, so that
// the ground truth can judge it pixel by pixel.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/frame.h"
#include "pipeline/passes.h"
#include "pipeline/render_context.h"
#include "pipeline/scene.h"
#include "raster/rasterizer.h"

namespace sl {

// One parameter a technique reads from `--set KEY=VALUE`.
struct TechniqueParameter {
  std::string name;
  std::string defaultValue;  // as text; empty means "not set"
  std::string units;         // e.g. "world units", "texels", "node name"
  std::string description;
};

// The parameters given on the command line, checked against a technique's
// declared ones. Throws InputError naming the problem.
class ParameterSet {
 public:
  ParameterSet() = default;  // nothing set: for techniques without parameters
  // Parses "KEY=VALUE" items; an unknown key or a missing '=' is an error.
  ParameterSet(const std::vector<std::string>& assignments, const std::vector<TechniqueParameter>& declared,
               std::string_view techniqueName);
  std::string text(std::string_view name) const;
  float number(std::string_view name) const;  // InputError if not a finite number
  bool isSet(std::string_view name) const;

 private:
  std::string technique_;
  std::map<std::string, std::string, std::less<>> values_;
};

struct FrameRequest {
  const Scene* scene = nullptr;
  Camera camera;
  std::vector<Light> lights;
  int width = 0, height = 0;
  // Fill Frame::shadowCaster when the technique can (diagnostics: the diff
  // report tells acne from other false shadow by it; costs a color target).
  bool recordShadowCasters = false;
  // Fill Frame::stencilFill when the technique draws stencil passes
  // (diagnostics: the report's fill heat map; costs a shader per fragment).
  bool recordStencilFill = false;
  // The light whose final stencil Frame::stencil keeps (the one the truth
  // counts crossings for and the diff judges).
  int stencilLight = 0;
  // A user clip plane for the camera's passes (pipeline/passes.h): only what
  // lies on its positive side is seen. A planar reflection renders its
  // reflected camera with the mirror's plane here. All zero: none.
  ClipPlane clipPlane{0.0f};
};

class Technique {
 public:
  virtual ~Technique() = default;
  virtual std::string_view name() const = 0;
  virtual std::string_view summary() const = 0;
  virtual std::vector<TechniqueParameter> parameters() const { return {}; }
  // True for the reflection techniques (they fill Frame::reflection); the
  // others are shadow techniques a reflection can take its shadows from.
  virtual bool drawsReflections() const { return false; }
  // The declared defaults overridden by "KEY=VALUE" assignments.
  ParameterSet parse(const std::vector<std::string>& assignments = {}) const {
    return ParameterSet(assignments, parameters(), name());
  }
  // Adds to the scene what the technique draws that the scene lacks
  // (planar-shadow's floor), before anything is rendered, so that the
  // ground truth and the reports see the same geometry as the technique.
  virtual void prepareScene(Scene& /*scene*/, const ParameterSet& /*parameters*/) const {}
  // Renders into `frame`, reusing its memory and the context's framebuffers.
  virtual void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                      Frame& frame) const = 0;
  // Convenience for tests and one-off renders.
  Frame render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters) const {
    Frame frame;
    render(context, request, parameters, frame);
    return frame;
  }
};

// Every technique, in the order `shadowlab techniques` lists them.
const std::vector<std::unique_ptr<Technique>>& techniqueRegistry();
// nullptr when there is no technique of that name.
const Technique* findTechnique(std::string_view name);

}  // namespace sl
