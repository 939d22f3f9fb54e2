#include "hierarchy/contact.h"

#include <algorithm>
#include <cmath>

#include "geometry/clip.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"

namespace penumbra {
namespace {

/// The part of convex polygon `poly` on the side dot(m, x − o) ≥ −eps (geometry/clip.h); crossing points
/// are interpolated once per crossed edge, so the two sides share them.
std::vector<Vec3> clipHalf(const std::vector<Vec3>& poly, const Vec3& o, const Vec3& m, double eps) {
  return clipLoopToHalfSpace(poly, [&](const Vec3& x) { return dot(m, x - o); }, eps);
}

/// Removes consecutive repeats (within eps) that clipping leaves when a vertex lies on the cut.
std::vector<Vec3> cleaned(std::vector<Vec3> v, double eps) {
  std::vector<Vec3> out;
  for (const Vec3& p : v)
    if (out.empty() || length(p - out.back()) > eps) out.push_back(p);
  while (out.size() > 1 && length(out.front() - out.back()) <= eps) out.pop_back();
  return out;
}

struct Cutter {
  std::vector<Vec3> outline;  ///< convex, on the receiver's plane, counter-clockwise about its normal
};

}  // namespace

std::vector<std::vector<std::vector<Vec3>>> contactFootprints(const Scene& scene, const ContactSplitOptions& options) {
  const int n = static_cast<int>(scene.polygons.size());
  std::vector<std::vector<std::vector<Vec3>>> out(n);
  std::vector<double> diameter(n);
  for (int i = 0; i < n; ++i) diameter[i] = polygonDiameter(scene.polygons[i].vertices);
  for (int r = 0; r < n; ++r) {
    const Polygon& R = scene.polygons[r];
    // A two-sided surface and its twin must stay one pair of the same outline (the ray caster traces
    // them as one), and a footprint hides one side only: they are not split (a known limit: the bias
    // stays on two-sided receivers; splitting both along the union of both sides' footprints would lift it)
    if (R.twin >= 0) continue;
    const Vec3& nr = R.normal;
    const Vec3& o = R.vertices[0];
    const double eps = tol::kPlanarity * diameter[r];       // on-the-plane tolerance of R
    const double minArea = tol::kDegenerateArea * diameter[r] * diameter[r];
    // Footprints on R: polygons parallel to R, wholly within the gap in front of it
    for (int a = 0; a < n; ++a) {
      if (a == r) continue;
      const Polygon& A = scene.polygons[a];
      const double c = dot(A.normal, nr);
      if (std::fabs(c) < 1 - options.parallel) continue;
      const double gap = options.gap * diameter[a];
      bool inFront = true;
      double nearest = INFINITY;
      for (const Vec3& v : A.vertices) {
        const double d = dot(nr, v - o);
        if (d < -eps || d > gap + eps) inFront = false;
        nearest = std::min(nearest, d);
      }
      if (!inFront) continue;
      // Coplanar and facing the same way (a decal on R): neither hides the other; leave it alone
      if (c > 0 && nearest <= eps) continue;
      // A projected onto R's plane, clipped to R (both convex), counter-clockwise about R's normal
      std::vector<Vec3> f;
      for (const Vec3& v : A.vertices) f.push_back(v - nr * dot(nr, v - o));
      if (c < 0) std::reverse(f.begin(), f.end());  // A faces R: its loop runs the other way
      const size_t rn = R.vertices.size();
      for (size_t k = 0; k < rn && f.size() >= 3; ++k) {
        const Vec3& p = R.vertices[k];
        const Vec3 inward = cross(nr, R.vertices[(k + 1) % rn] - p);
        f = clipHalf(f, p, normalize(inward), eps);
      }
      f = cleaned(std::move(f), eps);
      if (f.size() < 3) continue;
      const double area = polygonArea(f);
      if (area <= minArea || area >= R.area * (1 - tol::kWholeReceiver)) continue;  // nothing hidden, or all of R
      out[r].push_back(std::move(f));
    }
  }
  return out;
}

Scene splitContactFootprints(const Scene& scene, const ContactSplitOptions& options, ContactSplitStats* stats,
                             std::vector<int>* inputPolygon) {
  Scene out = scene;
  const int n = static_cast<int>(scene.polygons.size());
  std::vector<int> origin(n);
  for (int i = 0; i < n; ++i) origin[i] = i;
  ContactSplitStats st;
  const std::vector<std::vector<std::vector<Vec3>>> footprints = contactFootprints(scene, options);

  for (int r = 0; r < n; ++r) {
    const Polygon& R = scene.polygons[r];
    const Vec3& nr = R.normal;
    const double diameter = polygonDiameter(R.vertices);
    const double eps = tol::kPlanarity * diameter;
    const double minArea = tol::kDegenerateArea * diameter * diameter;
    std::vector<Cutter> cutters;
    for (const std::vector<Vec3>& f : footprints[r]) cutters.push_back({f});
    if (cutters.empty()) continue;

    // Cut R by each footprint: the part outside each footprint edge in turn is a convex piece, what is
    // left inside all of them is the footprint's own piece.
    std::vector<std::vector<Vec3>> pieces{R.vertices};
    for (const Cutter& cut : cutters) {
      std::vector<std::vector<Vec3>> next;
      for (const std::vector<Vec3>& piece : pieces) {
        // Pieces the footprint does not overlap stay whole (the footprint's edge lines would cut them)
        std::vector<Vec3> overlap = piece;
        for (size_t k = 0; k < cut.outline.size() && overlap.size() >= 3; ++k)
          overlap = clipHalf(overlap, cut.outline[k],
                             normalize(cross(nr, cut.outline[(k + 1) % cut.outline.size()] - cut.outline[k])), eps);
        overlap = cleaned(std::move(overlap), eps);
        if (overlap.size() < 3 || polygonArea(overlap) <= minArea) {
          next.push_back(piece);
          continue;
        }
        std::vector<Vec3> rest = piece;
        bool applied = false;
        const size_t cn = cut.outline.size();
        for (size_t k = 0; k < cn && rest.size() >= 3; ++k) {
          const Vec3& p = cut.outline[k];
          const Vec3 inward = normalize(cross(nr, cut.outline[(k + 1) % cn] - p));
          std::vector<Vec3> outside = cleaned(clipHalf(rest, p, inward * -1.0, eps), eps);
          std::vector<Vec3> inside = cleaned(clipHalf(rest, p, inward, eps), eps);
          const bool outPart = outside.size() >= 3 && polygonArea(outside) > minArea;
          const bool inPart = inside.size() >= 3 && polygonArea(inside) > minArea;
          if (!inPart) break;  // the piece lies outside this footprint: it stays whole
          if (outPart) {
            next.push_back(std::move(outside));
            applied = true;
          }
          rest = std::move(inside);
          if (k + 1 == cn) {
            next.push_back(std::move(rest));
            rest.clear();
          }
        }
        if (!rest.empty()) {
          // Not inside the footprint after all: undo the cuts of this piece
          if (applied) {
            // the pieces cut off plus the remainder tile `piece` exactly; keep them (a valid split)
            next.push_back(std::move(rest));
          } else {
            next.push_back(piece);
          }
        }
      }
      pieces.swap(next);
      ++st.footprints;
    }
    if (pieces.size() <= 1) continue;
    ++st.receiversSplit;
    for (size_t k = 0; k < pieces.size(); ++k) {
      Polygon piece = R;
      piece.vertices = pieces[k];
      piece.area = polygonArea(piece.vertices);
      if (k == 0) {
        out.polygons[r] = std::move(piece);
      } else {
        out.polygons.push_back(std::move(piece));
        origin.push_back(r);
        ++st.polygonsAdded;
      }
    }
  }
  out.lights.clear();
  for (int i = 0; i < static_cast<int>(out.polygons.size()); ++i)
    if (out.isLight(i)) out.lights.push_back(i);
  if (stats) *stats = st;
  if (inputPolygon) *inputPolygon = std::move(origin);
  return out;
}

}  // namespace penumbra
