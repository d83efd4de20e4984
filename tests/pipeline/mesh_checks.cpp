#include "mesh_checks.h"

#include <cmath>
#include <map>
#include <tuple>
#include <utility>

namespace sl::test {

EdgeReport weldedEdges(const MeshInstance& mesh, float quantum) {
  // Weld: one id per grid cell.
  std::map<std::tuple<long long, long long, long long>, int> idOfCell;
  std::vector<int> welded(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 q = mesh.positions[i] / quantum;
    const auto cell = std::make_tuple(std::llround(q.x), std::llround(q.y), std::llround(q.z));
    welded[i] = idOfCell.try_emplace(cell, int(idOfCell.size())).first->second;
  }

  // Count each undirected edge, and how often it runs from lower to higher id.
  std::map<std::pair<int, int>, std::pair<int, int>> uses;  // edge -> (total, forward)
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const int a = welded[mesh.indices[t + size_t(k)]], b = welded[mesh.indices[t + size_t((k + 1) % 3)]];
      if (a == b) continue;  // collapsed by welding
      auto& use = uses[{std::min(a, b), std::max(a, b)}];
      ++use.first;
      if (a < b) ++use.second;
    }
  }

  EdgeReport report;
  report.edges = uses.size();
  for (const auto& [edge, use] : uses) {
    if (use.first == 1)
      ++report.boundary;
    else if (use.first > 2)
      ++report.nonManifold;
    else if (use.second != 1)
      ++report.inconsistent;
  }
  return report;
}

double signedVolume(const MeshInstance& mesh) {
  double volume = 0.0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::dvec3 p0 = mesh.positions[mesh.indices[t]];
    const glm::dvec3 p1 = mesh.positions[mesh.indices[t + 1]];
    const glm::dvec3 p2 = mesh.positions[mesh.indices[t + 2]];
    volume += glm::dot(p0, glm::cross(p1, p2)) / 6.0;
  }
  return volume;
}

}  // namespace sl::test
