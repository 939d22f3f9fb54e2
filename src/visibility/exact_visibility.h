#pragma once
/// The exact oracle of ARCHITECTURE §4.1: the part of a light polygon visible from a point,
///   V(x) = S' \ ∪_k π_x(O_k ∩ shaft),
/// S' the light clipped to the receiver's tangent half-space at x, the shaft the pyramid from x over S',
/// π_x the central projection from x onto the light's plane. Decisions are exact (CGAL Epeck) from the
/// double inputs; the visible loops are converted back to double for Lambert's formula.
#include <cstdint>
#include <memory>

#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/source_visibility.h"
#include "visibility/visible_source.h"

namespace penumbra {

/// What visibleSource computes beyond the numbers.
enum class VisibleSourceDetail : uint8_t {
  kNumbers,  ///< form factors, areas, path; no loops (cheapest: the Boolean difference is skipped)
  kLoops,    ///< plus the loops of V(x), unlabelled
  kLabels,   ///< plus a label per vertex, in canonical order (VisibleSource)
};

/// Counters of the paths taken since construction (all threads; relaxed, exact once calls returned).
struct ExactVisibilityStats {
  uint64_t calls = 0;
  uint64_t none = 0;        ///< light behind x or behind x's tangent plane
  uint64_t unoccluded = 0;  ///< fast path: no occluder survived the shaft cull, no CGAL
  uint64_t umbra = 0;       ///< one occluder covers the whole shaft, no CGAL
  uint64_t exact = 0;       ///< exact clipping / Boolean operations
};

/// Occluders of a query: every scene polygon except the light, the receiver, polygons exactly coplanar
/// with the light, and polygons wholly behind the light's plane or outside the shaft.
///
/// Algorithm per query (visibleSource):
///  1. S' = the light clipped to n·(y − x) ≥ 0 (double; exactly when the light straddles the plane).
///     x on or behind the light's plane, or S' empty: kNone, all zero.
///  2. Shaft cull (double, conservative: planes pushed outward by a margin far above rounding): each
///     candidate polygon is clipped against the planes through x and the edges of S' and the light's
///     plane. None left: V = S' (kUnoccluded, no CGAL). A closed, outward-oriented polygon group (a box)
///     with the light outside its bounding box contributes only the faces that x is behind (the last
///     surface a segment leaving the solid crosses is such a face).
///  3. Umbra test (double, conservative): one convex occluder whose projection contains S' → V = ∅
///     (kUmbra, no CGAL).
///  4. Exact (kExact): each survivor is clipped exactly to the cone from x over the light enlarged 20×
///     and to the light's plane (only where a double test cannot show it wholly inside), centrally
///     projected onto the light's exact plane in 2D (the coordinate of the normal's largest component
///     dropped, then an exact rational turn of the frame so that axis-parallel edges do not produce
///     equal coordinates). A convex closed group wholly inside that cone becomes one piece, the convex
///     hull of its projected vertices. Then V = S' \ ∪ pieces with CGAL Polygon_set_2 (Epeck); a convex
///     piece containing S' gives V = ∅ and, for numbers only, a single convex piece P gives
///     F(V) = F(S') − F(S' ∩ P) without an arrangement.
///  5. Labels: an output vertex equal to a source vertex or a projected occluder vertex is that point;
///     otherwise the projected segments through it are found with exact predicates (VertexLabel's rule
///     in degenerate cases). Hull pieces carry the labels of the solid's vertices and edges.
/// Exactness assumes planar polygons are exactly planar; for a light whose vertices are not exactly
/// coplanar, its plane is the one through its three best-spread vertices and the others are projected
/// onto it from x. An occluder vertex exactly at x (x on an occluder's boundary) is dropped from that
/// occluder's loop (its projection is undefined; for a planar occluder the projection has zero area).
///
/// Cost (Release, one thread, shipped rooms, random floor points): ~2–5 µs on the fast paths, 0.2 ms
/// (desk_chair, ~3 pieces) to 0.6 ms (books, ~6 pieces) on the exact path, two thirds of it in the
/// Boolean operations; 20–45 µs per call on average (73–95% of floor points take a fast path).
///
/// Thread-safe: all exact objects are local to a call. Per-light data (candidate occluders, planes) are
/// built at construction for Scene::lights; other polygons used as `light` are accepted, with an O(scene)
/// setup per call.
class ExactVisibility : public SourceVisibility {
 public:
  /// `scene` must outlive this object. `caster` is not used by the exact computation (it is accepted so
  /// that every SourceVisibility is built alike). O(total vertices × log) plus O(polygons) per light.
  ExactVisibility(const Scene& scene, const RayCaster& caster);
  ~ExactVisibility() override;
  ExactVisibility(const ExactVisibility&) = delete;
  ExactVisibility& operator=(const ExactVisibility&) = delete;

  /// V(x) for the light polygon `light` seen from x with unit normal n on polygon `receiver` (-1: none).
  /// Loops and labels as `detail` asks (labels by default; kLabels costs ~15% more than kNumbers on the
  /// exact path, nothing on the fast paths).
  VisibleSource visibleSource(const Vec3& x, const Vec3& n, int receiver, int light,
                              VisibleSourceDetail detail = VisibleSourceDetail::kLabels) const;

  /// visibleSource with VisibleSourceDetail::kNumbers; `seed` is ignored.
  SourceSample evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const override;

  bool exact() const override { return true; }

  ExactVisibilityStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace penumbra
