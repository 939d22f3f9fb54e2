#pragma once
/// The visible part of a light source from one point, as labelled loops: the answer of the exact oracle
/// (ExactVisibility, ARCHITECTURE §4.1) and the *structure* a backprojection stores per discontinuity-mesh
/// face (§4.2). No CGAL here: the discontinuity mesh and the backprojection compare these labels.
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/vec3.h"

namespace penumbra {

/// One generator of the visible region's boundary, a point or a line on the light's plane after central
/// projection from the receiving point x. Occluder features are *canonical*: of all scene polygons with a
/// vertex at exactly the same position, the lowest (polygon, vertex index) names it; of all polygons with
/// an edge between exactly the same two positions (either direction), the lowest (polygon, edge index).
/// Edge i of a polygon runs from vertex i to vertex i+1 (mod n). The declaration order of Type is the
/// order used to break ties in degenerate cases (see VertexLabel).
struct Feature {
  enum class Type : uint8_t {
    kSourceVertex,    ///< light vertex `index` (polygon = the light)
    kSourceEdge,      ///< light edge `index` (polygon = the light)
    kOccluderVertex,  ///< vertex `index` of scene polygon `polygon`, projected from x
    kOccluderEdge,    ///< edge `index` of scene polygon `polygon`, projected from x
    kHorizon,         ///< the receiver's tangent plane at x cut with the light's plane (polygon, index = -1)
    kOccluderTrace,   ///< the line where polygon `polygon` crosses the light's plane (index = -1): only
                      ///< for occluders piercing the light's plane
  };
  Type type = Type::kSourceVertex;
  int polygon = -1;
  int index = -1;

  auto operator<=>(const Feature&) const = default;
  bool isLine() const { return type != Type::kSourceVertex && type != Type::kOccluderVertex; }
};

/// What makes a vertex of the visible region, exactly: a source vertex, a projected occluder vertex, or
/// the crossing of two projected lines (ARCHITECTURE §4.2 gives the position of each kind at any point).
/// Totally ordered and comparable (kind, then a, then b), so label structures compare exactly.
///
/// Degenerate vertices (more than two lines through one point, a projected occluder vertex on a line):
/// a point feature wins over lines (the smallest such point when several coincide); otherwise `a` is the
/// smallest line feature through the vertex and `b` the smallest one not parallel to it (so the pair
/// always defines the position). "Smallest" is Feature's order.
struct VertexLabel {
  enum class Kind : uint8_t {
    kSourceVertex,               ///< a = source vertex
    kSourceEdgeOccluderEdge,     ///< a = source edge, b = occluder edge
    kOccluderVertex,             ///< a = occluder vertex
    kOccluderEdgeOccluderEdge,   ///< a < b, both occluder edges
    kHorizon,                    ///< a = source or occluder edge, b = horizon: the light straddles x's
                                 ///< tangent plane
    kTrace,                      ///< a line and an occluder trace (occluder piercing the light's plane)
  };
  Kind kind = Kind::kSourceVertex;
  Feature a;
  Feature b;  ///< unused (default) for point kinds

  auto operator<=>(const VertexLabel&) const = default;

  /// The label of a point feature (source or occluder vertex).
  static VertexLabel point(const Feature& f);
  /// The label of the crossing of two distinct line features, in canonical order (a < b); the kind
  /// follows from the types.
  static VertexLabel lines(const Feature& f, const Feature& g);
};

/// Readable form for test failures and logs, e.g. "SE(2)xOE(7:1)".
std::string toString(const Feature& f);
std::string toString(const VertexLabel& label);

/// One boundary loop on the light's plane: 3D points (double, converted from the exact vertices) and
/// their labels, labels[i] for points[i]. Labels are empty when they were not asked for.
struct VisibleLoop {
  std::vector<Vec3> points;
  std::vector<VertexLabel> labels;
};

/// One connected piece of the visible region: its outer boundary, counter-clockwise about the light's
/// normal (so counter-clockwise seen from x: positive in Lambert's formula, geometry/form_factor.h), and
/// its holes, clockwise about it.
struct VisiblePolygon {
  VisibleLoop outer;
  std::vector<VisibleLoop> holes;
};

/// How an answer was obtained (for statistics and benchmarks).
enum class VisibilityPath : uint8_t {
  kNone,        ///< x is not in front of the light, or the light is wholly behind x's tangent plane
  kUnoccluded,  ///< no occluder survived the double-precision shaft cull: V = S', no exact arithmetic
  kUmbra,       ///< one occluder covers the whole shaft (double test with margins): V = ∅
  kExact,       ///< exact clipping, projection and Boolean operations (CGAL)
};

/// The visible region V(x) of a light from a point, and the numbers derived from it.
struct VisibleSource {
  /// In canonical order when labelled: each loop starts at its smallest label, holes are sorted by their
  /// first label, polygons by their outer loop's first label. Empty when nothing is visible.
  std::vector<VisiblePolygon> polygons;
  double formFactor = 0;            ///< Lambert's formula over V(x)
  double unoccludedFormFactor = 0;  ///< Lambert's formula over S' (the light clipped to x's tangent half-space)
  double visibleFraction = 0;       ///< area(V) / area(S'), in [0, 1]; 0 when S' is empty
  double visibleArea = 0;           ///< area(V) (scene units²)
  double frontArea = 0;             ///< area(S')
  VisibilityPath path = VisibilityPath::kNone;
  int exactOccluders = 0;  ///< occluder pieces that reached the exact Boolean operations
};

/// True when both answers have the same labelled structure: the same polygons, loops and labels in the
/// same (canonical) order. Positions are not compared. Requires labelled answers.
bool sameStructure(const VisibleSource& a, const VisibleSource& b);

}  // namespace penumbra
