// Coordinate snapping on load (docs/decisions.md, "Near-coincidences snapped on load"): along each axis,
// vertex coordinates that differ by less than the snap distance are made equal, so that the contacts a
// model meant are exact coincidences for every later stage (the discontinuity mesh, the exact oracle,
// the ray caster) alike.

#include "scene/snap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "geometry/polygon.h"

namespace penumbra::detail {
namespace {

/// One vertex coordinate along the current axis: its value and where it lives.
struct Coordinate {
  double value;
  int polygon, vertex;
};

/// The value a run of nearly equal coordinates takes: the one most vertices already have (so exact
/// values stay where the model has them), ties to the smallest magnitude, then the smallest value.
double representative(const std::vector<Coordinate>& run) {
  std::map<double, int> count;
  for (const Coordinate& c : run) ++count[c.value];
  double best = run.front().value;
  int bestCount = 0;
  for (const auto& [v, n] : count)
    if (n > bestCount || (n == bestCount && std::fabs(v) < std::fabs(best))) best = v, bestCount = n;
  return best;
}

}  // namespace

SnapReport snapCoordinates(std::vector<Polygon>& polygons, double relative) {
  SnapReport report;
  if (!(relative > 0) || polygons.empty()) return report;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Polygon& p : polygons)
    for (const Vec3& v : p.vertices)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  const double diagonal = length(hi - lo);
  report.distance = relative * diagonal;
  if (!(report.distance > 0)) return report;

  const std::vector<Polygon> original = polygons;
  std::vector<char> touched(polygons.size(), 0);
  for (int a = 0; a < 3; ++a) {
    std::vector<Coordinate> cs;
    for (int i = 0; i < static_cast<int>(polygons.size()); ++i)
      for (int k = 0; k < static_cast<int>(polygons[i].vertices.size()); ++k)
        cs.push_back({polygons[i].vertices[k][a], i, k});
    std::sort(cs.begin(), cs.end(), [](const Coordinate& x, const Coordinate& y) { return x.value < y.value; });
    // Runs of coordinates each within the snap distance of the previous one (single linkage). A run
    // longer than a few snap distances is a chain of distinct features closer than the snap distance
    // (e.g. a finely tessellated curve): it is left as it is, since no one value stands for it.
    for (size_t b = 0; b < cs.size();) {
      size_t e = b + 1;
      while (e < cs.size() && cs[e].value - cs[e - 1].value <= report.distance) ++e;
      if (cs[e - 1].value != cs[b].value) {
        if (cs[e - 1].value - cs[b].value > 4 * report.distance) {
          ++report.ambiguousRuns;
        } else {
          const std::vector<Coordinate> run(cs.begin() + static_cast<long>(b), cs.begin() + static_cast<long>(e));
          const double r = representative(run);
          for (const Coordinate& c : run) {
            if (c.value == r) continue;
            polygons[c.polygon].vertices[c.vertex][a] = r;
            touched[c.polygon] = 1;
          }
        }
      }
      b = e;
    }
  }

  // A polygon that snapping would bend out of its plane (a tilted face whose vertices met different
  // runs), close up an edge, shrink to half its area or turn over keeps its input coordinates.
  for (size_t i = 0; i < polygons.size(); ++i) {
    if (!touched[i]) continue;
    Polygon& p = polygons[i];
    const Polygon& o = original[i];
    const double diameter = polygonDiameter(o.vertices);
    const Vec3 n = newellNormal(p.vertices);
    const double area = 0.5 * length(n);
    bool repeats = false;  // an edge shorter than the snap distance closed up
    for (size_t k = 0; k < p.vertices.size(); ++k)
      repeats = repeats || p.vertices[k] == p.vertices[(k + 1) % p.vertices.size()];
    const bool planar = p.vertices.size() == 3 ||
                        planarityDeviation(p.vertices) <= planarityDeviation(o.vertices) + 1e-15 * diameter;
    if (repeats || !planar || !(area >= 0.5 * o.area) || !(dot(n, o.normal) > 0)) {
      p = o;
      ++report.keptPolygons;
      continue;
    }
    p.normal = normalize(n);
    p.area = area;
    for (size_t k = 0; k < p.vertices.size(); ++k) {
      const double d = length(p.vertices[k] - o.vertices[k]);
      if (d > 0) ++report.movedVertices, report.largestMove = std::max(report.largestMove, d);
    }
    ++report.snappedPolygons;
    if (report.firstLine == 0) report.firstLine = p.sourceLine;
  }
  return report;
}

}  // namespace penumbra::detail
