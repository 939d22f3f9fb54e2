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
///  1. S' = the light clipped to n·(y − x) ≥ 0 (double; exact when the light straddles the plane).
///  2. Shaft cull (double, conservative: planes pushed outward by a margin far above rounding): each
///     candidate polygon is clipped against the shaft's side planes and the light's plane. None left:
///     V = S' (fast path, no CGAL). A closed, outward-oriented polygon group (a box) with the light
///     outside its bounding box contributes only its faces that x is behind (the last surface a segment
///     leaving the solid crosses is such a face), halving the work on closed objects.
///  3. Umbra test (double, conservative): one convex occluder whose projection contains S' → V = ∅.
///  4. Exact: each survivor is clipped to the shaft (Epeck, exact planes through x and the light's
///     edges), centrally projected onto the light's exact plane in 2D (dropping the coordinate of the
///     normal's largest component), unioned (Polygon_set_2 aggregated join) and subtracted from S'.
///  5. Labels: each output vertex equal to a source / projected occluder vertex is that point; otherwise
///     the projected segments through it are found with exact predicates (VertexLabel's rule in
///     degenerate cases).
/// Exactness assumes planar polygons are exactly planar; for a light whose vertices are not exactly
/// coplanar, its plane is the one through its three best-spread vertices and the others are projected
/// onto it from x. An occluder vertex exactly at x (x on an occluder's boundary) is dropped from that
/// occluder's loop (its projection is undefined; for a planar occluder the projection has zero area).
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
  /// Loops and labels as `detail` asks (labels by default). Cost: ~1–3 µs on the fast paths; on the exact
  /// path roughly 0.1–0.5 ms per surviving occluder piece (docs in the benchmark report).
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
