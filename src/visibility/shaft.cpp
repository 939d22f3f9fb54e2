#include "visibility/shaft.h"

#include <cmath>

#include "geometry/plane.h"
#include "geometry/tolerances.h"

namespace penumbra {
namespace {

/// Facet planes of the convex hull of a few points, outward (the hull on their negative side; brute force
/// over triples: at most 4 + 8 points).
std::vector<Plane> hullPlanes(const std::vector<Vec3>& pts, double eps) {
  std::vector<Plane> out;
  const size_t m = pts.size();
  for (size_t i = 0; i < m; ++i)
    for (size_t j = i + 1; j < m; ++j)
      for (size_t k = j + 1; k < m; ++k) {
        Vec3 n = cross(pts[j] - pts[i], pts[k] - pts[i]);
        const double len = length(n);
        if (len <= eps * eps) continue;
        n = n / len;
        const double d = dot(n, pts[i]);
        int above = 0, below = 0;
        for (const Vec3& p : pts) {
          const double s = dot(n, p) - d;
          above += s > eps ? 1 : 0;
          below += s < -eps ? 1 : 0;
        }
        if (above > 0 && below > 0) continue;
        if (above > 0) out.push_back({-n, -d});
        else out.push_back({n, d});
      }
  return out;
}

/// True when segment [a, b] crosses the convex polygon strictly inside (by `margin`), a and b strictly
/// on opposite sides of its plane.
bool crossesInside(const Vec3& a, const Vec3& b, const Polygon& poly, double margin) {
  const Vec3& o = poly.vertices[0];
  const double da = dot(poly.normal, a - o), db = dot(poly.normal, b - o);
  if (!((da > margin && db < -margin) || (da < -margin && db > margin))) return false;
  const Vec3 x = a + (b - a) * (da / (da - db));
  const size_t n = poly.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = poly.vertices[i];
    const Vec3& q = poly.vertices[(i + 1) % n];
    const Vec3 inward = cross(poly.normal, q - p);
    if (dot(inward, x - p) <= margin * length(inward)) return false;
  }
  return true;
}

}  // namespace

ShaftClass classifyShaft(const Scene& scene, std::span<const Vec3> element, int receiver, int light) {
  const Polygon& L = scene.polygons[light];
  const Polygon& R = scene.polygons[receiver];
  std::vector<Vec3> pts(element.begin(), element.end());
  pts.insert(pts.end(), L.vertices.begin(), L.vertices.end());
  Bounds3 box;
  for (const Vec3& p : pts) box.extend(p);
  const double scale = std::max(length(box.diagonal()), tol::kDivisionFloor);
  // Margins: far above double rounding of the coordinates, far below any modelled feature.
  const double eps = 1e3 * tol::kDegenerateArea * scale;  // 1e-7 × size
  const std::vector<Plane> hull = hullPlanes(pts, eps);

  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(scene.polygons.size()); ++i) {
    if (i == receiver || i == light) continue;
    const Polygon& X = scene.polygons[i];
    // Nothing on or behind the receiver's plane, or on or behind the light's plane, can block.
    bool behindReceiver = true, behindLight = true;
    for (const Vec3& v : X.vertices) {
      behindReceiver = behindReceiver && dot(R.normal, v - R.vertices[0]) <= eps;
      behindLight = behindLight && dot(L.normal, v - L.vertices[0]) <= eps;
    }
    if (behindReceiver || behindLight) continue;
    // Strictly beyond one facet of the hull: outside the shaft.
    bool separated = false;
    for (const Plane& h : hull) {
      bool beyond = true;
      for (const Vec3& v : X.vertices)
        if (h.value(v) <= eps) {
          beyond = false;
          break;
        }
      if (beyond) {
        separated = true;
        break;
      }
    }
    if (!separated) candidates.push_back(i);
  }
  if (candidates.empty()) return ShaftClass::kUnoccluded;

  // Umbra proof: one convex occluder crossed by every corner-to-light-vertex segment.
  for (int i : candidates) {
    bool all = true;
    for (const Vec3& c : element) {
      for (const Vec3& s : L.vertices)
        if (!crossesInside(c, s, scene.polygons[i], eps)) {
          all = false;
          break;
        }
      if (!all) break;
    }
    if (all) return ShaftClass::kOccluded;
  }
  return ShaftClass::kPartial;
}

}  // namespace penumbra
