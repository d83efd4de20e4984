// Every case of the hostile-input corpus in-process: malformed files are
// refused with one line naming the file and the problem; hostile geometry
// loads with its note and renders with every technique and the truth
// without a NaN or an out-of-range value in any buffer.
#include <cmath>

#include <gtest/gtest.h>

#include "../pipeline/gltf_fixture.h"
#include "../techniques/technique_test_util.h"
#include "hostile_corpus.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/technique.h"

namespace sl {
namespace {

namespace fs = std::filesystem;

class HostileCorpus : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    cases_ = new std::vector<test::HostileCase>(test::writeHostileCorpus(dir_->path()));
  }
  static void TearDownTestSuite() {
    delete cases_;
    delete dir_;
  }
  static fs::path path(const test::HostileCase& c) { return dir_->path() / c.file; }
  static inline test::TempDir* dir_ = nullptr;
  static inline std::vector<test::HostileCase>* cases_ = nullptr;
};

TEST_F(HostileCorpus, HoldsBothKinds) {
  size_t refused = 0;
  for (const auto& c : *cases_) refused += c.refused;
  EXPECT_GE(refused, 50u);
  EXPECT_GE(cases_->size() - refused, 10u);
}

TEST_F(HostileCorpus, MalformedFilesAreRefusedWithOneLineNamingTheProblem) {
  for (const test::HostileCase& c : *cases_) {
    if (!c.refused) continue;
    SCOPED_TRACE(c.name);
    try {
      loadGltf(path(c));
      ADD_FAILURE() << "loaded, expected an error containing '" << c.expect << "'";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path(c).string()), std::string::npos) << message;
      EXPECT_NE(message.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    }
    if (!c.canary.empty()) {
      EXPECT_FALSE(fs::exists(dir_->path() / c.canary)) << "a URI was expanded by a shell";
    }
  }
}

bool allFinite(const std::vector<glm::vec4>& values) {
  for (const glm::vec4& v : values)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.w)) return false;
  return true;
}

bool allWithin(const std::vector<float>& values, float lo, float hi) {
  for (float v : values)
    if (!(v >= lo && v <= hi)) return false;  // NaN fails too
  return true;
}

TEST_F(HostileCorpus, HostileGeometryLoadsWithItsNote) {
  for (const test::HostileCase& c : *cases_) {
    if (c.refused) continue;
    SCOPED_TRACE(c.name);
    const Scene scene = loadGltf(path(c));
    if (c.expect.empty()) continue;
    bool noted = false;
    for (const std::string& line : scene.log) noted |= line.find(c.expect) != std::string::npos;
    EXPECT_TRUE(noted) << "no load note containing '" << c.expect << "'";
  }
}

TEST_F(HostileCorpus, HostileGeometryRendersFiniteWithEveryTechniqueAndTheTruth) {
  for (const test::HostileCase& c : *cases_) {
    if (c.refused) continue;
    for (const auto& technique : techniqueRegistry()) {
      SCOPED_TRACE(c.name + " / " + std::string(technique->name()));
      Scene scene = loadGltf(path(c));
      addDefaultViewAndLights(scene);
      // Small maps: the hostile part is the geometry, not the resolution.
      bool hasSize = false;
      for (const TechniqueParameter& p : technique->parameters()) hasSize |= p.name == "size";
      const ParameterSet parameters = technique->parse(hasSize ? std::vector<std::string>{"size=256"}
                                                               : std::vector<std::string>{});
      technique->prepareScene(scene, parameters);
      FrameRequest request = test::smallRequest(scene, 48, 32);
      request.recordShadowCasters = true;
      RenderContext context({2, 16});
      const Frame frame = technique->render(context, request, parameters);
      EXPECT_TRUE(allFinite(frame.color));
      EXPECT_TRUE(allFinite(frame.position));
      EXPECT_TRUE(allFinite(frame.normal));
      EXPECT_TRUE(allWithin(frame.depth, 0.0f, 1.0f));
      EXPECT_TRUE(allWithin(frame.visibility, 0.0f, 1.0f));
      const truth::TruthFrame truth = truth::GroundTruth(scene).compute(frame, request.camera, request.lights, {});
      EXPECT_TRUE(allWithin(truth.visibility, 0.0f, 1.0f));
    }
  }
}

}  // namespace
}  // namespace sl
