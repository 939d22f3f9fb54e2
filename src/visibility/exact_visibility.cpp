#include "visibility/exact_visibility.h"

// The only translation unit of the visibility module that includes CGAL (compile time: ~40 s).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>

#include "core/error.h"
#include "geometry/clip.h"
#include "geometry/form_factor.h"
#include "geometry/polygon.h"
#include "geometry/predicates.h"
#include "geometry/tolerances.h"
#include "geometry/vec2.h"

namespace penumbra {

namespace {

// Two kernels. The clipping, the central projection and the labels are computed in plain exact rationals
// (EK: Simple_cartesian over GMP rationals, no laziness); the Boolean operations run on Epeck points built
// as leaves from those exact values. Projected points lie exactly on common lines all the time (axis-
// parallel edges of boxes project to equal coordinates), which forces exact evaluation; a deep lazy DAG
// costs ~50 µs to evaluate (each node is a std::call_once, a futex syscall here), a leaf ~2 µs.
using K = CGAL::Exact_predicates_exact_constructions_kernel;
using EK = K::Exact_kernel;
using EFT = EK::FT;
using XP3 = EK::Point_3;
using XV3 = EK::Vector_3;
using XP2 = EK::Point_2;
using EP3 = K::Point_3;
using EP2 = K::Point_2;

/// Segment traits whose point equality and xy-comparison first recognise the same point object. The
/// arrangement code compares every curve end with the vertex it was copied to (Arr_overlay_traits_2),
/// and without this shortcut each such comparison of equal points is an exact evaluation.
class SegmentTraits : public CGAL::Arr_segment_traits_2<K> {
  using Base = CGAL::Arr_segment_traits_2<K>;

 public:
  class Equal_2 {
   public:
    explicit Equal_2(const Base::Equal_2& base) : m_base(base) {}
    bool operator()(const Point_2& p, const Point_2& q) const {
      if (p.identical(q)) return true;
      const CGAL::Bbox_2 a = p.bbox(), b = q.bbox();
      if (a.xmax() < b.xmin() || b.xmax() < a.xmin() || a.ymax() < b.ymin() || b.ymax() < a.ymin()) return false;
      return m_base(p, q);
    }
    bool operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const {
      return (*this)(a.left(), b.left()) && (*this)(a.right(), b.right());
    }

   private:
    Base::Equal_2 m_base;
  };
  Equal_2 equal_2_object() const { return Equal_2(Base::equal_2_object()); }

  class Compare_xy_2 {
   public:
    explicit Compare_xy_2(const Base::Compare_xy_2& base) : m_base(base) {}
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const {
      if (p.identical(q)) return CGAL::EQUAL;
      return m_base(p, q);
    }

   private:
    Base::Compare_xy_2 m_base;
  };
  Compare_xy_2 compare_xy_2_object() const { return Compare_xy_2(Base::compare_xy_2_object()); }
};
using GpsTraits = CGAL::Gps_segment_traits_2<K, std::vector<K::Point_2>, SegmentTraits>;
using Polygon2 = GpsTraits::Polygon_2;
using PolygonWithHoles2 = GpsTraits::Polygon_with_holes_2;
using PolygonSet2 = CGAL::General_polygon_set_2<GpsTraits>;
using FType = Feature::Type;

// The double-precision filters' tolerances (kCullMargin, kUmbraMargin, kInPlane) are in
// geometry/tolerances.h.

/// The exact path clips occluders to the cone over the light enlarged this many times about its centroid.
constexpr double kEnlarge = 20;
/// The 2D frame of the light's plane is the dropped-axis frame (u, v) turned by the exact similarity
/// (u, v) → (u − k v, k u + v): axis-parallel edges (every box in the shipped scenes) would otherwise
/// give projected points exactly equal coordinates, and every lexicographic comparison between such
/// points has to be decided exactly. k is an arbitrary dyadic with no special geometric meaning.
constexpr double kFrameTurn = 871.0 / 4096.0;
EP3 toExact(const Vec3& v) { return EP3(v.x, v.y, v.z); }
XP3 toRational(const Vec3& v) { return XP3(v.x, v.y, v.z); }
/// An Epeck point whose exact value is known: a leaf, cheap to compare in degenerate cases.
EP2 leaf(const XP2& p) { return EP2(EP2::Rep(p)); }


/// Lowest (polygon, index) naming each occluder vertex / edge (VertexLabel's canonical features).
struct Canonical {
  std::vector<int> offset;  ///< per polygon: first slot in the arrays below
  std::vector<std::pair<int, int>> vertex;
  std::vector<std::pair<int, int>> edge;
  Feature vertexFeature(int p, int i) const {
    auto [q, j] = vertex[offset[p] + i];
    return {FType::kOccluderVertex, q, j};
  }
  Feature edgeFeature(int p, int i) const {
    auto [q, j] = edge[offset[p] + i];
    return {FType::kOccluderEdge, q, j};
  }
};

/// A closed, outward-oriented group of polygons (a box): shared vertices and edges by exact position.
struct ClosedGroup {
  Bounds3 bounds;
  std::vector<int> polygons;
  std::vector<Vec3> vertices;        ///< distinct positions
  std::vector<Feature> vertexLabel;  ///< canonical occluder-vertex feature of each
  std::map<std::pair<int, int>, Feature> edges;  ///< (lower, higher local vertex) → canonical edge feature
  /// Every vertex on or behind every face's plane (exactly) and every face exactly planar: the solid's
  /// projection from an outside point is the convex hull of its projected vertices.
  bool convex = false;
};

/// A candidate occluder of one light: its vertices (copied, contiguous) and filter data.
struct Candidate {
  int polygon = -1;
  int first = 0;  ///< into LightData::vertices
  int count = 0;
  /// Member of a closed, outward-oriented group with the light outside the group's bounding box: only
  /// faces that x is behind can be the last surface a segment to the light crosses.
  bool backFaceCull = false;
  int firstTriangle = 0;  ///< into LightData::triangleNormals (count − 2 fan triangles) when backFaceCull
  int group = -1;         ///< convex closed group (hull path), or -1
};

/// Everything about one light that does not depend on the query point.
struct LightData {
  int polygon = -1;
  std::vector<Vec3> light;  ///< the light's vertices
  Vec3 normal;              ///< unit normal of the exact plane (below), in double, on the emitting side
  double offset = 0;        ///< normal · vertex: the exact plane in double, for filters
  AxisFrame frame;          ///< the unoriented dominant-axis frame of `normal` (before the turn below)
  bool flip = false;        ///< frame.mirrored(normal): 2D counter-clockwise is clockwise about the normal
  std::array<int, 3> planeVertices{0, 1, 2};  ///< the exact plane passes through these light vertices
  bool exactlyPlanar = true;                  ///< every light vertex is exactly on that plane
  bool axisAligned = false;                   ///< every light vertex has the same coordinate `frame.drop`
  std::vector<Candidate> candidates;
  std::vector<Vec3> vertices;         ///< candidate vertices, contiguous
  std::vector<Vec3> triangleNormals;  ///< fan triangle normals (unnormalised) for back-face culls
};

/// One plane of the double shaft: value(v) = dot(normal, v) − offset ≥ −margin inside.
struct DoublePlane {
  Vec3 normal;
  double offset = 0;
  double margin = 0;
  double value(const Vec3& v) const { return dot(normal, v) - offset; }
};

/// A vertex of S' in double, with the feature of the edge leaving it.
struct FrontVertex {
  Vec3 p;
  VertexLabel label;
  Feature edge;
};

/// A vertex of an exact loop: position, the feature of the edge to the next vertex, and the vertex's own
/// feature when it is an original (not clip-generated) vertex.
struct ExactVertex {
  XP3 p;
  Feature edge;
  Feature vertex;
  bool original = false;
};

/// A projected loop vertex in 2D.
struct Vertex2 {
  EP2 p;
  Feature edge;
  Feature vertex;
  bool original = false;
};

struct PointFeature {
  EP2 p;
  Feature f;
};
struct LineFeature {
  K::Segment_2 s;
  Feature f;
  CGAL::Bbox_2 box;
};

bool overlaps(const CGAL::Bbox_2& a, const CGAL::Bbox_2& b) {
  return a.xmin() <= b.xmax() && b.xmin() <= a.xmax() && a.ymin() <= b.ymax() && b.ymin() <= a.ymax();
}

/// Exact point equality with the interval boxes tested first (Epeck's own == was measured to evaluate
/// exactly whenever one coordinate's intervals overlap).
bool samePoint(const EP2& a, const EP2& b) { return a.identical(b) || (overlaps(a.bbox(), b.bbox()) && a == b); }

/// The central projection from x onto the light's exact plane, in the light's turned 2D frame (dropped-axis
/// coordinates (au, av) turned by kFrameTurn): exactly in GMP rationals, or as an interval enclosure.
/// The plane is coordinate ax = axisValue for axis-aligned lights, else the plane through planeVertices.
/// t = g(x) / (g(x) − g(p)) does not depend on the sign or scale of the plane's normal.
struct Projector {
  using AT = EP2::Rep::AT;
  using Interval = CGAL::Interval_nt<false>;

  int ax = 2, au = 0, av = 1;
  bool axisAligned = false;
  double axisValue = 0;
  Vec3 x;
  std::array<Vec3, 3> planeVertices;

  XP2 exact(const Vec3& p) const {
    const XP3 X(x.x, x.y, x.z), P(p.x, p.y, p.z);
    EFT gx, gp;
    if (axisAligned) {
      gx = X[ax] - EFT(axisValue);
      gp = P[ax] - EFT(axisValue);
    } else {
      const XP3 a = toRational(planeVertices[0]);
      const XV3 nrm = CGAL::cross_product(toRational(planeVertices[1]) - a, toRational(planeVertices[2]) - a);
      gx = nrm * (X - a);
      gp = nrm * (P - a);
    }
    const EFT t = gx / (gx - gp);
    return turn(X[au] + t * (P[au] - X[au]), X[av] + t * (P[av] - X[av]));
  }

  AT approx(const Vec3& p) const {
    CGAL::Protect_FPU_rounding<true> guard;
    Interval gx, gp;
    if (axisAligned) {
      gx = Interval(x[ax]) - axisValue;
      gp = Interval(p[ax]) - axisValue;
    } else {
      const Vec3& a = planeVertices[0];
      const Vec3& b = planeVertices[1];
      const Vec3& c = planeVertices[2];
      Interval nrm[3];
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        nrm[i] = (Interval(b[j]) - a[j]) * (Interval(c[k]) - a[k]) - (Interval(b[k]) - a[k]) * (Interval(c[j]) - a[j]);
      }
      gx = nrm[0] * (Interval(x.x) - a.x) + nrm[1] * (Interval(x.y) - a.y) + nrm[2] * (Interval(x.z) - a.z);
      gp = nrm[0] * (Interval(p.x) - a.x) + nrm[1] * (Interval(p.y) - a.y) + nrm[2] * (Interval(p.z) - a.z);
    }
    const Interval t = gx / (gx - gp);
    return turn(Interval(x[au]) + t * (Interval(p[au]) - x[au]), Interval(x[av]) + t * (Interval(p[av]) - x[av]));
  }

  /// The frame turn (u, v) → (u − k v, k u + v), exactly and in intervals.
  static XP2 turn(const EFT& u, const EFT& v) {
    const EFT k = kFrameTurn;
    return XP2(u - k * v, k * u + v);
  }
  static AT turn(const Interval& u, const Interval& v) { return AT(u - kFrameTurn * v, kFrameTurn * u + v); }
  /// Inverse of the turn, in double: (u, v) from turned (a, b).
  static std::pair<double, double> unturn(double a, double b) {
    const double k = kFrameTurn, s = 1 + k * k;
    return {(a + k * b) / s, (b - k * a) / s};
  }
};

/// An Epeck point whose exact value is computed only when a predicate cannot decide from its interval
/// approximation: the projection of a double vertex, one node instead of a DAG of ~10 lazy numbers.
class ProjectedPointRep final : public EP2::Rep::Self_rep {
  using Base = EP2::Rep::Self_rep;

 public:
  ProjectedPointRep(const Projector& projector, const Vec3& p)
      : Base(projector.approx(p)), m_projector(&projector), m_p(p) {}
  void update_exact() const override {
    auto* e = new typename Base::Indirect(m_projector->exact(m_p));
    this->set_at(e);
    this->set_ptr(e);
  }

 private:
  const Projector* m_projector;  ///< outlives every point of the query
  Vec3 m_p;
};

EP2 projected(const Projector& projector, const Vec3& p) { return EP2(EP2::Rep(new ProjectedPointRep(projector, p))); }

/// Sutherland–Hodgman in exact arithmetic, keeping value(p) ≥ 0; edges created along the plane get
/// `clipFeature`. Leaves `loop` empty when fewer than 3 vertices remain.
template <class Value>
void clipExact(std::vector<ExactVertex>& loop, const Value& value, const Feature& clipFeature) {
  const size_t n = loop.size();
  std::vector<EFT> values;
  std::vector<CGAL::Sign> signs;
  values.reserve(n);
  signs.reserve(n);
  bool anyNegative = false;
  for (const ExactVertex& v : loop) {
    values.push_back(value(v.p));
    signs.push_back(CGAL::sign(values.back()));
    anyNegative |= signs.back() == CGAL::NEGATIVE;
  }
  if (!anyNegative) return;
  auto crossing = [&](size_t i, size_t j) {
    const EFT t = values[i] / (values[i] - values[j]);
    return loop[i].p + (loop[j].p - loop[i].p) * t;
  };
  std::vector<ExactVertex> out;
  out.reserve(n + 2);
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const CGAL::Sign si = signs[i], sj = signs[j];
    if (si != CGAL::NEGATIVE) {
      ExactVertex v = loop[i];
      // On the plane with the next vertex outside: the edge leaving v runs along the plane
      if (si == CGAL::ZERO && sj == CGAL::NEGATIVE) v.edge = clipFeature;
      out.push_back(v);
      if (si == CGAL::POSITIVE && sj == CGAL::NEGATIVE) out.push_back({crossing(i, j), clipFeature, {}, false});
    } else if (sj == CGAL::POSITIVE) {
      out.push_back({crossing(i, j), loop[i].edge, {}, false});
    }
  }
  if (out.size() < 3) out.clear();
  loop.swap(out);
}

/// The part of the counter-clockwise loop `c` to the left of (or on) every edge of the counter-clockwise
/// convex polygon `p` (Sutherland–Hodgman with filtered predicates and lazy crossing points). Empty when
/// fewer than 3 vertices remain.
std::vector<EP2> clipConvex(std::vector<EP2> c, const Polygon2& p) {
  std::vector<EP2> out;
  std::vector<CGAL::Orientation> side;
  const size_t m = p.size();
  for (size_t e = 0; e < m && c.size() >= 3; ++e) {
    const EP2& a = p[e];
    const EP2& b = p[(e + 1) % m];
    const size_t n = c.size();
    side.resize(n);
    for (size_t i = 0; i < n; ++i) side[i] = CGAL::orientation(a, b, c[i]);
    out.clear();
    for (size_t i = 0; i < n; ++i) {
      const size_t j = (i + 1) % n;
      if (side[i] != CGAL::RIGHT_TURN) out.push_back(c[i]);
      if ((side[i] == CGAL::LEFT_TURN && side[j] == CGAL::RIGHT_TURN) ||
          (side[i] == CGAL::RIGHT_TURN && side[j] == CGAL::LEFT_TURN)) {
        const auto hit = CGAL::intersection(K::Line_2(a, b), K::Line_2(c[i], c[j]));
        out.push_back(boost::get<EP2>(*hit));
      }
    }
    c.swap(out);
  }
  if (c.size() < 3) c.clear();
  return c;
}

/// The loop's vertices with exact duplicates removed (the zero-length edge's feature is dropped).
void removeDuplicates(std::vector<Vertex2>& loop) {
  bool changed = true;
  while (changed && loop.size() >= 2) {
    changed = false;
    for (size_t i = 0; i < loop.size() && loop.size() >= 2; ++i) {
      const size_t j = (i + 1) % loop.size();
      if (samePoint(loop[i].p, loop[j].p)) {
        // Keep the original vertex's identity, and the edge leaving the later one
        Vertex2 merged = loop[j].original ? loop[j] : loop[i];
        merged.edge = loop[j].edge;
        loop[i] = merged;
        loop.erase(loop.begin() + static_cast<long>(j));
        changed = true;
      }
    }
  }
}

/// Points of a 2D loop without collinear (zero-turn) vertices.
template <class Point>
std::vector<Point> withoutCollinear(std::vector<Point> pts) {
  bool changed = true;
  while (changed && pts.size() >= 3) {
    changed = false;
    for (size_t i = 0; i < pts.size() && pts.size() >= 3; ++i) {
      const size_t prev = (i + pts.size() - 1) % pts.size(), next = (i + 1) % pts.size();
      if (CGAL::collinear(pts[prev], pts[i], pts[next])) {
        pts.erase(pts.begin() + static_cast<long>(i));
        changed = true;
      }
    }
  }
  if (pts.size() < 3) pts.clear();
  return pts;
}

/// Rotates a labelled loop so that its smallest label comes first.
void canonicalRotate(VisibleLoop& loop) {
  if (loop.labels.empty()) return;
  const auto first = std::min_element(loop.labels.begin(), loop.labels.end()) - loop.labels.begin();
  std::rotate(loop.labels.begin(), loop.labels.begin() + first, loop.labels.end());
  std::rotate(loop.points.begin(), loop.points.begin() + first, loop.points.end());
}

/// Canonical order of a labelled answer (VisibleSource::polygons).
void canonicalOrder(std::vector<VisiblePolygon>& polygons) {
  for (VisiblePolygon& p : polygons) {
    canonicalRotate(p.outer);
    for (VisibleLoop& h : p.holes) canonicalRotate(h);
    std::sort(p.holes.begin(), p.holes.end(),
              [](const VisibleLoop& a, const VisibleLoop& b) { return a.labels < b.labels; });
  }
  std::sort(polygons.begin(), polygons.end(),
            [](const VisiblePolygon& a, const VisiblePolygon& b) { return a.outer.labels < b.outer.labels; });
}

/// Signed area of a 3D planar loop about `normal`.
double signedArea(const std::vector<Vec3>& loop, const Vec3& normal) {
  return 0.5 * dot(newellNormal(loop), normal);
}

}  // namespace

/// A clip plane of the exact path: through x and an edge of the light enlarged kEnlarge times about its
/// centroid, with its double twin (same formula, same orientation) for the "wholly inside" filter.
struct ExactPlane {
  Vec3 a, b;                          ///< the enlarged light edge
  bool flipped = false;               ///< normal = −(a − x) × (b − x)
  mutable std::optional<XV3> normal;  ///< value(p) = normal · (p − X) ≥ 0 inside; built when first needed
  DoublePlane approx;
};

/// The exact path's state for one query, shared by its steps (ExactVisibility::Impl::exactPath): the
/// inputs, the light's exact plane and the central projection onto it, S' in 2D, the enlarged cone, and
/// the occluders' projected pieces with their features.
struct ExactQuery {
  ExactQuery(const LightData& d_, const Vec3& x_, const Vec3& n_, int receiver_, const std::vector<FrontVertex>& front_,
             double margin_, VisibleSourceDetail detail, VisibleSource& result_)
      : d(d_), x(x_), n(n_), receiver(receiver_), front(front_), margin(margin_),
        wantLoops(detail != VisibleSourceDetail::kNumbers), wantLabels(detail == VisibleSourceDetail::kLabels),
        result(result_), X(toRational(x_)), N(n_.x, n_.y, n_.z), ax(d_.frame.drop), au(d_.frame.u), av(d_.frame.v) {}

  const LightData& d;
  const Vec3& x;
  const Vec3& n;
  int receiver;
  const std::vector<FrontVertex>& front;
  double margin;
  bool wantLoops, wantLabels;
  VisibleSource& result;
  XP3 X;
  XV3 N;
  int ax, au, av;  ///< the light's frame (d.frame): dropped coordinate, 2D coordinates
  // The light's exact plane
  Projector projector;
  XP3 L0;
  XV3 planeNormal{0, 0, 0};
  bool axisUp = false;
  EFT axisValue;
  EFT gx;  ///< g(X): x's height above the light's plane, exact
  // S' in 2D, the clip planes, the projected pieces
  std::vector<Vertex2> s2;
  std::vector<EP2> sPts;  ///< s2's points, counter-clockwise
  std::vector<ExactPlane> planes;
  const DoublePlane* lightPlane = nullptr;  ///< the shaft's last plane (the light's, pushed out)
  std::vector<Polygon2> pieces;
  std::vector<char> pieceConvex;  // per piece: convex (counter-clockwise)
  std::vector<PointFeature> points;
  std::vector<LineFeature> lines;
  std::vector<std::pair<Feature, EP2>> projectedCache;  ///< projected vertices shared by several faces

  /// The light plane's exact value: > 0 on the emitting side.
  EFT g(const XP3& p) const {
    if (d.axisAligned) return axisUp ? p[ax] - axisValue : axisValue - p[ax];
    return planeNormal * (p - L0);
  }
  /// Central projection of an exact point from x onto the light's plane, in 2D; nullopt for x itself.
  std::optional<XP2> project(const XP3& p) const {
    const EFT depth = gx - g(p);
    if (CGAL::sign(depth) == CGAL::ZERO) return std::nullopt;
    const EFT t = gx / depth;
    return Projector::turn(X[au] + t * (p[au] - X[au]), X[av] + t * (p[av] - X[av]));
  }
  XP2 to2d(const XP3& p) const {
    if (d.exactlyPlanar) return Projector::turn(p[au], p[av]);
    return *project(p);
  }
  const XV3& exactNormal(const ExactPlane& pl) const {
    if (!pl.normal) {
      const XV3 nrm = CGAL::cross_product(toRational(pl.a) - X, toRational(pl.b) - X);
      pl.normal = pl.flipped ? -nrm : nrm;
    }
    return *pl.normal;
  }
  /// Projected vertices shared by several faces are one Epeck point (evaluated exactly at most once).
  EP2 projectedVertex(const Feature& f, const Vec3& p) {
    for (const auto& [key, value] : projectedCache)
      if (key == f) return value;
    projectedCache.emplace_back(f, projected(projector, p));
    return projectedCache.back().second;
  }
  bool insideAll(const Vec3& p) const {
    if (!(lightPlane->value(p) > lightPlane->margin)) return false;
    for (const ExactPlane& pl : planes)
      if (!(pl.approx.value(p) > pl.approx.margin)) return false;
    return true;
  }
  /// 2D → 3D on the light's plane, in double from the exact 2D point.
  Vec3 lift(const EP2& p) const {
    Vec3 out;
    std::tie(out[au], out[av]) = Projector::unturn(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
    out[ax] = d.axisAligned ? d.light[0][ax]
                            : (d.offset - d.normal[au] * out[au] - d.normal[av] * out[av]) / d.normal[ax];
    return out;
  }
};

struct ExactVisibility::Impl {
  const Scene& scene;
  double sceneScale = 1;  ///< bounding-box diagonal
  Canonical canonical;
  std::vector<int> closedGroup;       ///< per polygon: closed outward group id, or -1
  std::vector<ClosedGroup> groups;
  std::vector<int> lightSlot;         ///< per polygon: index into lights, or -1
  std::vector<LightData> lights;
  mutable std::array<std::atomic<uint64_t>, 5> counters{};

  explicit Impl(const Scene& s) : scene(s) {
    const Bounds3 b = scene.bounds();
    sceneScale = b.empty() ? 1.0 : std::max(length(b.diagonal()), tol::kDivisionFloor);
    buildCanonical();
    buildClosedGroups();
    lightSlot.assign(scene.polygons.size(), -1);
    for (int l : scene.lights) {
      if (lightSlot[l] >= 0) continue;
      lightSlot[l] = static_cast<int>(lights.size());
      lights.push_back(buildLight(l));
    }
  }

  // ---- Construction -------------------------------------------------------------------------------

  void buildCanonical() {
    using Key3 = std::array<double, 3>;
    auto key = [](const Vec3& v) { return Key3{v.x, v.y, v.z}; };
    std::map<Key3, std::pair<int, int>> vertexOwner;
    std::map<std::pair<Key3, Key3>, std::pair<int, int>> edgeOwner;
    const int np = static_cast<int>(scene.polygons.size());
    canonical.offset.resize(np + 1);
    for (int p = 0; p < np; ++p) {
      const std::vector<Vec3>& v = scene.polygons[p].vertices;
      canonical.offset[p] = static_cast<int>(canonical.vertex.size());
      for (int i = 0; i < static_cast<int>(v.size()); ++i) {
        // Polygons are visited in index order, so the first owner of a position is the lowest
        auto vit = vertexOwner.try_emplace(key(v[i]), p, i).first;
        canonical.vertex.push_back(vit->second);
        Key3 a = key(v[i]), c = key(v[(i + 1) % v.size()]);
        if (c < a) std::swap(a, c);
        auto eit = edgeOwner.try_emplace({a, c}, p, i).first;
        canonical.edge.push_back(eit->second);
      }
    }
    canonical.offset[np] = static_cast<int>(canonical.vertex.size());
  }

  /// Groups of polygons connected by shared edges that form a closed, consistently oriented surface
  /// enclosing positive volume (outward normals): every directed edge a→b is matched by exactly one b→a.
  void buildClosedGroups() {
    const int np = static_cast<int>(scene.polygons.size());
    closedGroup.assign(np, -1);
    std::vector<int> parent(np);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    // Union polygons sharing a canonical edge
    for (int p = 0; p < np; ++p) {
      const int nv = static_cast<int>(scene.polygons[p].vertices.size());
      for (int i = 0; i < nv; ++i) {
        const int owner = canonical.edge[canonical.offset[p] + i].first;
        parent[find(p)] = find(owner);
      }
    }
    using Key3 = std::array<double, 3>;
    std::map<std::pair<Key3, Key3>, int> directed;
    for (int p = 0; p < np; ++p) {
      const std::vector<Vec3>& v = scene.polygons[p].vertices;
      for (size_t i = 0; i < v.size(); ++i) {
        const Vec3& a = v[i];
        const Vec3& c = v[(i + 1) % v.size()];
        ++directed[{Key3{a.x, a.y, a.z}, Key3{c.x, c.y, c.z}}];
      }
    }
    std::vector<char> open(np, 0);
    std::vector<double> volume(np, 0);
    std::vector<Bounds3> bounds(np);
    for (int p = 0; p < np; ++p) {
      const std::vector<Vec3>& v = scene.polygons[p].vertices;
      const int root = find(p);
      for (size_t i = 0; i < v.size(); ++i) {
        const Vec3& a = v[i];
        const Vec3& c = v[(i + 1) % v.size()];
        const auto fw = directed.find({Key3{a.x, a.y, a.z}, Key3{c.x, c.y, c.z}});
        const auto bw = directed.find({Key3{c.x, c.y, c.z}, Key3{a.x, a.y, a.z}});
        if (fw->second != 1 || bw == directed.end() || bw->second != 1) open[root] = 1;
        bounds[root].extend(a);
      }
      // Divergence theorem: volume = Σ (centroid · area normal) / 3
      volume[root] += dot(polygonCentroid(v), newellNormal(v)) / 6.0;
    }
    std::vector<int> groupOf(np, -1);
    for (int p = 0; p < np; ++p) {
      const int root = find(p);
      if (open[root] || !(volume[root] > 0)) continue;
      if (groupOf[root] < 0) {
        groupOf[root] = static_cast<int>(groups.size());
        groups.emplace_back();
        groups.back().bounds = bounds[root];
      }
      closedGroup[p] = groupOf[root];
      groups[groupOf[root]].polygons.push_back(p);
    }
    for (ClosedGroup& g : groups) describeGroup(g);
  }

  /// Distinct vertices, edges and convexity of a closed group (exact predicates).
  void describeGroup(ClosedGroup& g) const {
    using Key3 = std::array<double, 3>;
    std::map<Key3, int> local;
    auto id = [&](int p, int i) {
      const Vec3& v = scene.polygons[p].vertices[i];
      auto [it, inserted] = local.try_emplace(Key3{v.x, v.y, v.z}, static_cast<int>(g.vertices.size()));
      if (inserted) {
        g.vertices.push_back(v);
        g.vertexLabel.push_back(canonical.vertexFeature(p, i));
      }
      return it->second;
    };
    for (int p : g.polygons) {
      const int nv = static_cast<int>(scene.polygons[p].vertices.size());
      for (int i = 0; i < nv; ++i) {
        const int a = id(p, i), b = id(p, (i + 1) % nv);
        g.edges.emplace(std::minmax(a, b), canonical.edgeFeature(p, i));
      }
    }
    g.convex = true;
    for (int p : g.polygons) {
      const std::vector<Vec3>& v = scene.polygons[p].vertices;
      const EP3 a = toExact(v[0]), b = toExact(v[1]), c = toExact(v[2]);
      for (const Vec3& w : v) g.convex &= CGAL::orientation(a, b, c, toExact(w)) == CGAL::COPLANAR;
      // Outward: the solid is on the negative side (counter-clockwise about the outward normal)
      for (const Vec3& w : g.vertices) g.convex &= CGAL::orientation(a, b, c, toExact(w)) != CGAL::POSITIVE;
      if (!g.convex) return;
    }
  }

  LightData buildLight(int l) const {
    LightData d;
    const Polygon& lp = scene.polygons[l];
    d.polygon = l;
    d.light = lp.vertices;
    const int nv = static_cast<int>(d.light.size());
    const Vec3 newell = newellNormal(d.light);
    // The exact plane: through v0 and the pair (v_i, v_{i+1}) spanning the largest triangle
    double best = -1;
    for (int i = 1; i + 1 < nv; ++i) {
      const double a = length(cross(d.light[i] - d.light[0], d.light[i + 1] - d.light[0]));
      if (a > best) {
        best = a;
        d.planeVertices = {0, i, i + 1};
      }
    }
    const EP3 p0 = toExact(d.light[d.planeVertices[0]]), p1 = toExact(d.light[d.planeVertices[1]]),
              p2 = toExact(d.light[d.planeVertices[2]]);
    d.normal = normalize(cross(d.light[d.planeVertices[1]] - d.light[d.planeVertices[0]],
                               d.light[d.planeVertices[2]] - d.light[d.planeVertices[0]]));
    if (dot(d.normal, newell) < 0) d.normal = -d.normal;
    d.offset = dot(d.normal, d.light[d.planeVertices[0]]);
    d.frame = AxisFrame::unoriented(d.normal);
    d.flip = d.frame.mirrored(d.normal);
    d.axisAligned = true;
    for (const Vec3& v : d.light) {
      d.exactlyPlanar &= CGAL::orientation(p0, p1, p2, toExact(v)) == CGAL::COPLANAR;
      d.axisAligned &= v[d.frame.drop] == d.light[0][d.frame.drop];
    }
    // Orientation of the front (emitting) side for exact tests
    const CGAL::Orientation frontSide = CGAL::orientation(p0, p1, p2, toExact(d.light[d.planeVertices[0]] + newell));
    PENUMBRA_CHECK(frontSide != CGAL::COPLANAR, "degenerate light polygon");
    Bounds3 lightBounds;
    for (const Vec3& v : d.light) lightBounds.extend(v);
    const double margin = tol::kCullMargin * sceneScale;
    // Closed groups the light is outside of: separated from the group's bounding box by a coordinate
    // plane, or the group wholly in front of the light's plane
    std::vector<char> groupEligible(groups.size(), 0), groupInFront(groups.size(), 1);
    for (int q = 0; q < static_cast<int>(scene.polygons.size()); ++q) {
      if (closedGroup[q] < 0) continue;
      for (const Vec3& w : scene.polygons[q].vertices)
        if (!(dot(d.normal, w) - d.offset > margin)) groupInFront[closedGroup[q]] = 0;
    }
    for (size_t g = 0; g < groups.size(); ++g) {
      const Bounds3& gb = groups[g].bounds;
      bool separated = false;
      for (int a = 0; a < 3; ++a)
        separated |= lightBounds.hi[a] < gb.lo[a] - margin || lightBounds.lo[a] > gb.hi[a] + margin;
      groupEligible[g] = separated || groupInFront[g];
    }

    for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p) {
      if (p == l) continue;
      const std::vector<Vec3>& v = scene.polygons[p].vertices;
      if (v.size() < 3) continue;
      // Coplanar with the light (blocks nothing: segments end on that plane) or wholly behind it
      bool anyFront = false, allOnPlane = true;
      for (const Vec3& q : v) {
        const CGAL::Orientation o = CGAL::orientation(p0, p1, p2, toExact(q));
        anyFront |= o == frontSide;
        allOnPlane &= o == CGAL::COPLANAR;
      }
      if (allOnPlane || !anyFront) continue;
      Candidate c;
      c.polygon = p;
      c.first = static_cast<int>(d.vertices.size());
      c.count = static_cast<int>(v.size());
      d.vertices.insert(d.vertices.end(), v.begin(), v.end());
      if (closedGroup[p] >= 0 && groups[closedGroup[p]].convex) c.group = closedGroup[p];
      // Back faces suffice for a closed outward group when the light is outside it
      if (closedGroup[p] >= 0 && groupEligible[closedGroup[p]]) {
        c.backFaceCull = true;
        c.firstTriangle = static_cast<int>(d.triangleNormals.size());
        for (size_t k = 1; k + 1 < v.size(); ++k) d.triangleNormals.push_back(cross(v[k] - v[0], v[k + 1] - v[0]));
      }
      d.candidates.push_back(c);
    }
    return d;
  }

  // ---- Query --------------------------------------------------------------------------------------

  VisibleSource query(const Vec3& x, const Vec3& n, int receiver, int lightIndex, VisibleSourceDetail detail) const {
    PENUMBRA_CHECK(lightIndex >= 0 && lightIndex < static_cast<int>(scene.polygons.size()),
                   "light index out of range");
    counters[0].fetch_add(1, std::memory_order_relaxed);
    if (lightSlot[lightIndex] >= 0) return queryLight(lights[lightSlot[lightIndex]], x, n, receiver, detail);
    const LightData temporary = buildLight(lightIndex);
    return queryLight(temporary, x, n, receiver, detail);
  }

  void count(VisibilityPath path) const {
    counters[1 + static_cast<int>(path)].fetch_add(1, std::memory_order_relaxed);
  }

  /// The point through which the tangent plane of a query passes: the receiver's first vertex when x is
  /// on a receiver (its normal n), so that every point of a receiver has the same horizon, the
  /// discontinuity mesh's (events.cpp clips the light by the receiver's plane through that vertex);
  /// otherwise x. A point of a receiver lies on its plane only up to rounding, and where a light edge
  /// lies in the receiver's plane (a box side aligned with the light's edge) the crossing of that edge
  /// with the plane through x wanders along the whole edge as x moves by an ulp (stress seeds 31, 72).
  Vec3 tangentAnchor(const Vec3& x, const Vec3& n, int receiver) const {
    if (receiver < 0 || receiver >= static_cast<int>(scene.polygons.size())) return x;
    const Polygon& r = scene.polygons[receiver];
    return r.normal == n ? r.vertices[0] : x;
  }

  /// S' in double: the light clipped to n·(y − a) ≥ 0 (a = tangentAnchor; signs exact), with labels.
  static std::vector<FrontVertex> frontPart(const LightData& d, const Vec3& a, const Vec3& n) {
    std::vector<FrontVertex> out;
    const int nv = static_cast<int>(d.light.size());
    const Feature horizon{FType::kHorizon, -1, -1};
    int prev = nv - 1;
    double dPrev = planeValue(n, a, d.light[prev]);
    for (int i = 0; i < nv; ++i) {
      const double di = planeValue(n, a, d.light[i]);
      const Feature prevEdge{FType::kSourceEdge, d.polygon, prev};
      if ((dPrev < 0 && di > 0) || (dPrev > 0 && di < 0)) {
        const double t = dPrev / (dPrev - di);
        const Vec3 p = d.light[prev] + (d.light[i] - d.light[prev]) * t;
        // Entering: the edge leaving the crossing is the rest of the source edge; leaving: the horizon
        out.push_back({p, VertexLabel::lines(prevEdge, horizon), di > 0 ? prevEdge : horizon});
      }
      if (di >= 0) {
        const Feature next{FType::kSourceEdge, d.polygon, i};
        const double dNext = planeValue(n, a, d.light[(i + 1) % nv]);
        out.push_back({d.light[i], VertexLabel::point({FType::kSourceVertex, d.polygon, i}),
                       (di == 0 && dNext < 0) ? horizon : next});
      }
      prev = i;
      dPrev = di;
    }
    if (out.size() < 3) out.clear();
    return out;
  }

  static VisibleLoop loopOf(const std::vector<FrontVertex>& front, bool labels) {
    VisibleLoop loop;
    for (const FrontVertex& f : front) {
      loop.points.push_back(f.p);
      if (labels) loop.labels.push_back(f.label);
    }
    return loop;
  }

  VisibleSource queryLight(const LightData& d, const Vec3& x, const Vec3& n, int receiver,
                           VisibleSourceDetail detail) const {
    VisibleSource result;
    const bool wantLoops = detail != VisibleSourceDetail::kNumbers;
    const bool wantLabels = detail == VisibleSourceDetail::kLabels;
    const double h = dot(d.normal, x) - d.offset;  // height of x above the light's plane
    if (!(h > 0)) {
      count(VisibilityPath::kNone);
      return result;
    }
    // Clip source against receiver plane
    const std::vector<FrontVertex> front = frontPart(d, tangentAnchor(x, n, receiver), n);
    std::vector<Vec3> frontLoop;
    for (const FrontVertex& f : front) frontLoop.push_back(f.p);
    const double frontArea = frontLoop.empty() ? 0.0 : signedArea(frontLoop, d.normal);
    if (front.empty() || !(frontArea > 0)) {
      count(VisibilityPath::kNone);
      return result;
    }
    result.frontArea = frontArea;
    result.unoccludedFormFactor = std::max(0.0, pointPolygonFormFactor(x, n, frontLoop));

    // Shaft planes in double, pushed outward by the margin
    const double margin = tol::kCullMargin * sceneScale;
    std::vector<DoublePlane> shaft;
    Vec3 centroid;
    for (const Vec3& p : frontLoop) centroid += p;
    centroid = centroid / static_cast<double>(frontLoop.size());
    for (size_t i = 0; i < frontLoop.size(); ++i) {
      Vec3 nrm = cross(frontLoop[i] - x, frontLoop[(i + 1) % frontLoop.size()] - x);
      const double len = length(nrm);
      if (!(len > 0)) continue;
      if (dot(nrm, centroid - x) < 0) nrm = -nrm;
      shaft.push_back({nrm, dot(nrm, x), margin * len});
    }
    shaft.push_back({d.normal, d.offset, margin});  // the light's plane: the x side is inside

    // Cull candidates against the shaft
    std::vector<int> survivors;
    for (int ci = 0; ci < static_cast<int>(d.candidates.size()); ++ci) {
      const Candidate& c = d.candidates[ci];
      if (c.polygon == receiver || inPlane(c.polygon, x, n)) continue;
      if (survivesCull(d, c, x, shaft, margin)) survivors.push_back(ci);
    }
    auto finishUnoccluded = [&](VisibilityPath path) {
      result.formFactor = result.unoccludedFormFactor;
      result.visibleArea = frontArea;
      result.visibleFraction = 1;
      if (wantLoops) {
        result.polygons.push_back({loopOf(front, wantLabels), {}});
        if (wantLabels) canonicalOrder(result.polygons);
      }
      result.path = path;
      count(path);
      return result;
    };
    if (survivors.empty()) return finishUnoccluded(VisibilityPath::kUnoccluded);

    // One occluder covering the whole shaft: umbra
    for (int ci : survivors) {
      if (coversShaft(d, d.candidates[ci], x, h, frontLoop, margin)) {
        result.path = VisibilityPath::kUmbra;
        count(VisibilityPath::kUmbra);
        return result;
      }
    }
    result.path = VisibilityPath::kExact;
    count(VisibilityPath::kExact);
    return exactPath(d, x, n, receiver, front, survivors, shaft, margin, detail, result);
  }

  /// Polygon p lies in the plane through x with unit normal n (kInPlane).
  bool inPlane(int p, const Vec3& x, const Vec3& n) const {
    const double inPlaneTol = tol::kInPlane * sceneScale;
    for (const Vec3& v : scene.polygons[p].vertices)
      if (!(std::fabs(dot(n, v - x)) <= inPlaneTol)) return false;
    return true;
  }

  /// Conservative double test: false only when the polygon certainly misses the open shaft (or is a
  /// front face of a closed group that x is clearly in front of).
  bool survivesCull(const LightData& d, const Candidate& c, const Vec3& x, const std::vector<DoublePlane>& shaft,
                    double margin) const {
    const Vec3* v = d.vertices.data() + c.first;
    if (c.backFaceCull) {
      bool front = true;
      for (int k = 0; k + 2 < c.count && front; ++k) {
        const Vec3& tn = d.triangleNormals[c.firstTriangle + k];
        front = dot(tn, x - v[0]) > margin * length(tn);
      }
      if (front) return false;
    }
    // All vertices outside one plane: culled; all inside every plane: survives without clipping
    bool straddles = false;
    for (const DoublePlane& pl : shaft) {
      int outside = 0, inside = 0;
      for (int k = 0; k < c.count; ++k) {
        const double s = pl.value(v[k]);
        outside += s < -pl.margin;
        inside += s > pl.margin;
      }
      if (outside == c.count) return false;
      straddles |= inside != c.count;
    }
    if (!straddles) return true;
    // Clip against the pushed-out planes (geometry/clip.h): nothing left means outside the shaft
    std::vector<Vec3> loop(v, v + c.count);
    for (const DoublePlane& pl : shaft) {
      loop = clipLoopToHalfSpace(loop, [&](const Vec3& p) { return pl.value(p) + pl.margin; });
      if (loop.empty()) return false;
    }
    return true;
  }

  /// Conservative double test: true only when the (triangle or quad) occluder certainly blocks every
  /// segment from x to S': all its vertices strictly between x's level and the light's plane, its
  /// projection from x convex, and every vertex of S' strictly inside it (fan triangles of a non-planar
  /// quad project onto the two halves of the convex projected quad, so the argument holds for them too).
  bool coversShaft(const LightData& d, const Candidate& c, const Vec3& x, double h,
                   const std::vector<Vec3>& front, double margin) const {
    if (c.count > 4) return false;
    const Vec3* v = d.vertices.data() + c.first;
    Vec3 r[4];
    double len[4];
    for (int k = 0; k < c.count; ++k) {
      const double g = dot(d.normal, v[k]) - d.offset;
      if (!(g > margin && g < h - margin)) return false;
      r[k] = v[k] - x;
      len[k] = length(r[k]);
    }
    // Convex projection: every turn has the same sign
    double sign = 0;
    for (int k = 0; k < c.count; ++k) {
      const int k1 = (k + 1) % c.count, k2 = (k + 2) % c.count;
      const double det = dot(cross(r[k], r[k1]), r[k2]);
      if (!(std::fabs(det) > tol::kUmbraMargin * len[k] * len[k1] * len[k2])) return false;
      if (sign == 0) sign = det > 0 ? 1 : -1;
      if (det * sign < 0) return false;
    }
    // Every S' vertex strictly inside every edge plane (x, v_k, v_k+1)
    for (const Vec3& s : front) {
      const Vec3 rs = s - x;
      const double ls = length(rs);
      for (int k = 0; k < c.count; ++k) {
        const int k1 = (k + 1) % c.count;
        const double det = dot(cross(r[k], r[k1]), rs) * sign;
        if (!(det > tol::kUmbraMargin * len[k] * len[k1] * ls)) return false;
      }
    }
    return true;
  }

  // ---- Exact path ---------------------------------------------------------------------------------

  /// The exact path: the visible part V of S' as seen from x, from the survivors of the cull, exactly.
  VisibleSource& exactPath(const LightData& d, const Vec3& x, const Vec3& n, int receiver,
                           const std::vector<FrontVertex>& front, const std::vector<int>& survivors,
                           const std::vector<DoublePlane>& shaft, double margin, VisibleSourceDetail detail,
                           VisibleSource& result) const {
    ExactQuery q(d, x, n, receiver, front, margin, detail, result);
    q.lightPlane = &shaft.back();
    if (!exactLightPlane(q) || !exactSourceInTangentHalfSpace(q)) {
      result = VisibleSource{};
      return result;
    }
    enlargedCone(q);
    projectSurvivors(q, survivors);
    if (dropPiecesMissingSource(q)) return result;  // umbra, decided exactly
    result.exactOccluders = static_cast<int>(q.pieces.size());
    visibleRegion(q);
    return result;
  }

  /// The light's exact plane: g(p) > 0 on the emitting side. False when x is not strictly in front of it.
  static bool exactLightPlane(ExactQuery& q) {
    const LightData& d = q.d;
    const int ax = q.ax, au = q.au, av = q.av;
    Projector& projector = q.projector;
    projector.ax = ax;
    projector.au = au;
    projector.av = av;
    projector.axisAligned = d.axisAligned;
    projector.axisValue = d.light[0][ax];
    projector.x = q.x;
    projector.planeVertices = {d.light[d.planeVertices[0]], d.light[d.planeVertices[1]], d.light[d.planeVertices[2]]};
    q.L0 = toRational(projector.planeVertices[0]);
    if (!d.axisAligned) {
      q.planeNormal = CGAL::cross_product(toRational(projector.planeVertices[1]) - q.L0,
                                          toRational(projector.planeVertices[2]) - q.L0);
      const Vec3 approx = cross(projector.planeVertices[1] - projector.planeVertices[0],
                                projector.planeVertices[2] - projector.planeVertices[0]);
      if (dot(approx, d.normal) < 0) q.planeNormal = -q.planeNormal;
    }
    q.axisUp = d.normal[ax] > 0;
    q.axisValue = d.light[0][ax];
    q.gx = q.g(q.X);
    return CGAL::sign(q.gx) == CGAL::POSITIVE;
  }

  /// Exact S': the light clipped to the tangent half-space (exactly, only when it straddles), in 2D. False
  /// when fewer than 3 vertices remain.
  bool exactSourceInTangentHalfSpace(ExactQuery& q) const {
    const LightData& d = q.d;
    const Vec3& x = q.x;
    const Vec3& n = q.n;
    const int nv = static_cast<int>(d.light.size());
    std::vector<ExactVertex> sLoop;
    for (int i = 0; i < nv; ++i)
      sLoop.push_back({toRational(d.light[i]), {FType::kSourceEdge, d.polygon, i},
                       {FType::kSourceVertex, d.polygon, i}, true});
    const Vec3 anchor = tangentAnchor(x, n, q.receiver);
    bool straddles = false;
    for (const Vec3& v : d.light) straddles |= !(planeValue(n, anchor, v) > q.margin * length(n));
    const Feature horizon{FType::kHorizon, -1, -1};
    const XP3 A = toRational(anchor);
    if (straddles) clipExact(sLoop, [&](const XP3& p) { return q.N * (p - A); }, horizon);
    std::vector<Vertex2>& s2 = q.s2;
    for (const ExactVertex& v : sLoop) s2.push_back({leaf(q.to2d(v.p)), v.edge, v.vertex, v.original});
    removeDuplicates(s2);
    if (s2.size() < 3) return false;
    // S''s features, and its points counter-clockwise
    for (const Vertex2& v : s2) {
      if (v.original) q.points.push_back({v.p, v.vertex});
    }
    for (size_t j = 0; j < s2.size(); ++j) {
      const K::Segment_2 seg(s2[j].p, s2[(j + 1) % s2.size()].p);
      q.lines.push_back({seg, s2[j].edge, seg.bbox()});
    }
    for (const Vertex2& v : s2) q.sPts.push_back(v.p);
    if (CGAL::orientation_2(q.sPts.begin(), q.sPts.end(), K()) == CGAL::CLOCKWISE) std::reverse(q.sPts.begin(), q.sPts.end());
    return true;
  }

  /// Clip planes for the occluders: through x and the edges of the light enlarged kEnlarge times about
  /// its centroid (double vertices, exact planes), so that the projections are bounded but no clip edge
  /// comes near S' (the Boolean operations then meet S' edges only in proper crossings). Parts behind
  /// the tangent plane need no clip: they project outside S'. Each exact plane has its double twin
  /// (same formula, same orientation) for the "wholly inside" filter.
  static void enlargedCone(ExactQuery& q) {
    const LightData& d = q.d;
    const Vec3& x = q.x;
    const int nv = static_cast<int>(d.light.size());
    Vec3 c;
    for (const Vec3& v : d.light) c += v;
    c = c / static_cast<double>(nv);
    std::vector<Vec3> big;
    for (const Vec3& v : d.light) big.push_back(c + (v - c) * kEnlarge);
    for (int i = 0; i < nv; ++i) {
      const Vec3& a = big[i];
      const Vec3& b = big[(i + 1) % nv];
      Vec3 approx = cross(a - x, b - x);
      // The centroid's ray is deep inside the enlarged cone: the double sign is certain
      const bool flipped = dot(approx, c - x) < 0;
      if (flipped) approx = -approx;
      q.planes.push_back({a, b, flipped, std::nullopt, {approx, dot(approx, x), q.margin * length(approx)}});
    }
  }

  /// A convex closed group wholly inside the cone projects to the convex hull of its projected vertices:
  /// one piece instead of up to three faces sharing edges. False when that does not apply (then its
  /// faces are processed one by one).
  bool hullPiece(ExactQuery& q, int gi) const {
    auto& pieces = q.pieces;
    auto& pieceConvex = q.pieceConvex;
    auto& points = q.points;
    auto& lines = q.lines;
    const ClosedGroup& grp = groups[gi];
    for (int p : grp.polygons)
      if (p == q.receiver) return false;
    for (const Vec3& w : grp.vertices)
      if (!q.insideAll(w)) return false;
    std::vector<EP2> proj, hull;
    for (size_t k = 0; k < grp.vertices.size(); ++k) proj.push_back(q.projectedVertex(grp.vertexLabel[k], grp.vertices[k]));
    CGAL::convex_hull_2(proj.begin(), proj.end(), std::back_inserter(hull), K());
    if (hull.size() < 3) return true;  // a solid seen as a segment covers nothing
    // Hull vertices back to group vertices; each hull edge must be an edge of the solid (not when a
    // face is seen edge-on, its vertices collinear on the hull boundary)
    std::vector<int> ids;
    for (const EP2& h : hull) {
      int id = -1;
      for (size_t k = 0; k < proj.size() && id < 0; ++k)
        if (h.identical(proj[k])) id = static_cast<int>(k);
      if (id < 0) return false;
      ids.push_back(id);
    }
    std::vector<Feature> edgeOf;
    for (size_t k = 0; k < ids.size(); ++k) {
      const auto it = grp.edges.find(std::minmax(ids[k], ids[(k + 1) % ids.size()]));
      if (it == grp.edges.end()) return false;
      edgeOf.push_back(it->second);
    }
    pieces.emplace_back(hull.begin(), hull.end());
    pieceConvex.push_back(1);
    if (q.wantLabels) {
      for (size_t k = 0; k < hull.size(); ++k) {
        points.push_back({hull[k], grp.vertexLabel[ids[k]]});
        const K::Segment_2 seg(hull[k], hull[(k + 1) % hull.size()]);
        lines.push_back({seg, edgeOf[k], seg.bbox()});
      }
    }
    return true;
  }

  /// Clip each survivor to the enlarged cone and the light's plane exactly, then project it: the pieces,
  /// with their features when labels are wanted.
  void projectSurvivors(ExactQuery& q, const std::vector<int>& survivors) const {
    std::vector<int> hullGroups, faceGroups;
    std::vector<ExactVertex> loop;
    std::vector<Vertex2> v2;
    for (int ci : survivors) {
      const Candidate& c = q.d.candidates[ci];
      if (c.group >= 0) {
        if (std::find(hullGroups.begin(), hullGroups.end(), c.group) != hullGroups.end()) continue;
        if (std::find(faceGroups.begin(), faceGroups.end(), c.group) == faceGroups.end()) {
          if (hullPiece(q, c.group)) {
            hullGroups.push_back(c.group);
            continue;
          }
          faceGroups.push_back(c.group);
        }
      }
      projectFace(q, c, loop, v2);
    }
  }

  /// One survivor's face clipped and projected (a piece, or its fan triangles when its projection is not
  /// simple; nothing when nothing of it is left). `loop` and `v2` are scratch.
  void projectFace(ExactQuery& q, const Candidate& c, std::vector<ExactVertex>& loop, std::vector<Vertex2>& v2) const {
    const LightData& d = q.d;
    const DoublePlane& lightPlane = *q.lightPlane;
    const Feature enlargedEdge{FType::kSourceEdge, -1, -1};  // never on V: outside S'
    auto& pieces = q.pieces;
    auto& pieceConvex = q.pieceConvex;
    const Vec3* v = d.vertices.data() + c.first;
    // Planes the polygon is wholly inside of (by the margin, in double) need no exact clip
    auto whollyInside = [&](const DoublePlane& pl) {
      for (int k = 0; k < c.count; ++k)
        if (!(pl.value(v[k]) > pl.margin)) return false;
      return true;
    };
    bool clip = !whollyInside(lightPlane);
    for (const ExactPlane& pl : q.planes) clip |= !whollyInside(pl.approx);
    v2.clear();
    if (!clip) {
      // The common case: every vertex strictly inside the cone, projected on demand
      for (int k = 0; k < c.count; ++k) {
        const Feature vf = canonical.vertexFeature(c.polygon, k);
        v2.push_back({q.projectedVertex(vf, v[k]), canonical.edgeFeature(c.polygon, k), vf, true});
      }
    } else {
      loop.clear();
      for (int k = 0; k < c.count; ++k)
        loop.push_back({toRational(v[k]), canonical.edgeFeature(c.polygon, k), canonical.vertexFeature(c.polygon, k), true});
      for (const ExactPlane& pl : q.planes) {
        if (whollyInside(pl.approx)) continue;
        const XV3& nrm = q.exactNormal(pl);
        clipExact(loop, [&](const XP3& p) { return nrm * (p - q.X); }, enlargedEdge);
        if (loop.empty()) break;
      }
      if (loop.empty()) return;
      if (!whollyInside(lightPlane)) {
        clipExact(loop, [&](const XP3& p) { return q.g(p); }, Feature{FType::kOccluderTrace, c.polygon, -1});
        if (loop.empty()) return;
      }
      // Project; a vertex at x itself has no projection and is dropped
      for (const ExactVertex& e : loop) {
        if (std::optional<XP2> p2 = q.project(e.p)) v2.push_back({leaf(*p2), e.edge, e.vertex, e.original});
      }
    }
    removeDuplicates(v2);
    if (v2.size() < 3) return;
    std::vector<EP2> pts;
    for (const Vertex2& e : v2) pts.push_back(e.p);
    pts = withoutCollinear(std::move(pts));
    if (pts.size() < 3) return;
    // Orientation and convexity with filtered predicates (projections of convex polygons are convex)
    size_t left = 0, right = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      const CGAL::Orientation o = CGAL::orientation(pts[k], pts[(k + 1) % pts.size()], pts[(k + 2) % pts.size()]);
      left += o == CGAL::LEFT_TURN;
      right += o == CGAL::RIGHT_TURN;
    }
    if (right == pts.size()) std::reverse(pts.begin(), pts.end());
    if (left == pts.size() || right == pts.size()) {
      pieces.emplace_back(pts.begin(), pts.end());
      pieceConvex.push_back(1);
    } else {
      // Not convex: a non-planar polygon seen nearly edge-on. Decide exactly; a self-intersecting
      // projection is replaced by its fan triangles, each simple
      std::vector<XP2> xs;
      for (const EP2& p : pts) xs.push_back(CGAL::exact(p));
      const CGAL::Sign area = CGAL::sign(CGAL::polygon_area_2(xs.begin(), xs.end(), EK()));
      if (area == CGAL::ZERO) return;
      if (area == CGAL::NEGATIVE) std::reverse(pts.begin(), pts.end());
      if (area == CGAL::NEGATIVE) std::reverse(xs.begin(), xs.end());
      if (CGAL::is_simple_2(xs.begin(), xs.end(), EK())) {
        pieces.emplace_back(pts.begin(), pts.end());
        pieceConvex.push_back(0);
      } else {
        for (size_t k = 1; k + 1 < pts.size(); ++k) {
          std::array<EP2, 3> tri{pts[0], pts[k], pts[k + 1]};
          const CGAL::Orientation o = CGAL::orientation(tri[0], tri[1], tri[2]);
          if (o == CGAL::COLLINEAR) continue;
          if (o == CGAL::CLOCKWISE) std::swap(tri[1], tri[2]);
          pieces.emplace_back(tri.begin(), tri.end());
          pieceConvex.push_back(1);
        }
      }
    }
    if (q.wantLabels) {
      for (size_t k = 0; k < v2.size(); ++k) {
        if (v2[k].original) q.points.push_back({v2[k].p, v2[k].vertex});
        const FType t = v2[k].edge.type;
        // Edges along the enlarged cone never reach S'
        if (t != FType::kOccluderEdge && t != FType::kOccluderTrace) continue;
        const K::Segment_2 seg(v2[k].p, v2[(k + 1) % v2.size()].p);
        q.lines.push_back({seg, v2[k].edge, seg.bbox()});
      }
    }
  }

  /// Pieces whose bounding box misses S''s do not matter: dropped. True (and the result set to umbra) when
  /// a convex piece contains S' and hides it all.
  static bool dropPiecesMissingSource(ExactQuery& q) {
    const std::vector<EP2>& sPts = q.sPts;
    auto& pieces = q.pieces;
    auto& pieceConvex = q.pieceConvex;
    VisibleSource& result = q.result;
    CGAL::Bbox_2 sBox = sPts[0].bbox();
    for (const EP2& p : sPts) sBox += p.bbox();
    size_t kept = 0;
    for (size_t k = 0; k < pieces.size(); ++k) {
      if (!overlaps(pieces[k].bbox(), sBox)) continue;
      if (pieceConvex[k]) {
        bool covers = true;
        const size_t m = pieces[k].size();
        for (size_t e = 0; e < m && covers; ++e)
          for (const EP2& p : sPts)
            if (CGAL::orientation(pieces[k][e], pieces[k][(e + 1) % m], p) == CGAL::RIGHT_TURN) {
              covers = false;
              break;
            }
        if (covers) {
          // Umbra, decided exactly
          const double frontArea = result.frontArea, unoccluded = result.unoccludedFormFactor;
          const int count = result.exactOccluders;
          result = VisibleSource{};
          result.frontArea = frontArea;
          result.unoccludedFormFactor = unoccluded;
          result.exactOccluders = count + 1;
          result.path = VisibilityPath::kExact;
          return true;
        }
      }
      pieces[kept] = std::move(pieces[k]);
      pieceConvex[kept] = pieceConvex[k];
      ++kept;
    }
    pieces.resize(kept);
    pieceConvex.resize(kept);
    return false;
  }

  /// V = S' minus the pieces, as loops on the light's plane, with its form factor and area (no arrangement
  /// for numbers only and one convex piece: F(V) = F(S') − F(S' ∩ P)).
  void visibleRegion(ExactQuery& q) const {
    const LightData& d = q.d;
    const Vec3& x = q.x;
    const Vec3& n = q.n;
    const bool wantLoops = q.wantLoops, wantLabels = q.wantLabels;
    const std::vector<EP2>& sPts = q.sPts;
    const auto& pieces = q.pieces;
    const auto& pieceConvex = q.pieceConvex;
    const auto& front = q.front;
    VisibleSource& result = q.result;
    if (pieces.empty()) {
      // Nothing of the survivors is in front of S': V = S'
      result.formFactor = result.unoccludedFormFactor;
      result.visibleArea = result.frontArea;
      result.visibleFraction = 1;
      if (wantLoops) {
        result.polygons.push_back({loopOf(front, wantLabels), {}});
        if (wantLabels) canonicalOrder(result.polygons);
      }
      return;
    }

    if (!wantLoops && pieces.size() == 1 && pieceConvex[0]) {
      // Numbers only, one convex piece: F(V) = F(S') − F(S' ∩ P), no arrangement
      std::vector<Vec3> inter;
      for (const EP2& p : clipConvex(sPts, pieces[0])) inter.push_back(q.lift(p));
      if (d.flip) std::reverse(inter.begin(), inter.end());
      const double fHidden = inter.empty() ? 0.0 : pointPolygonFormFactor(x, n, inter);
      const double aHidden = inter.empty() ? 0.0 : signedArea(inter, d.normal);
      result.formFactor = std::clamp(result.unoccludedFormFactor - fHidden, 0.0, result.unoccludedFormFactor);
      result.visibleArea = std::clamp(result.frontArea - aHidden, 0.0, result.frontArea);
      result.visibleFraction = result.visibleArea / result.frontArea;
      return;
    }

    // V = S' \ ∪ pieces (the pieces reach beyond S': only their part inside S' matters)
    PolygonSet2 occluded;
    occluded.join(pieces.begin(), pieces.end());
    PolygonSet2 visible(Polygon2(sPts.begin(), sPts.end()));
    visible.difference(occluded);
    std::vector<PolygonWithHoles2> parts;
    visible.polygons_with_holes(std::back_inserter(parts));

    auto makeLoop = [&](const Polygon2& boundary) {
      // Numbers only: the loop's vertices as they come (collinear ones change nothing)
      std::vector<EP2> pts(boundary.vertices_begin(), boundary.vertices_end());
      if (wantLoops) pts = withoutCollinear(std::move(pts));
      VisibleLoop l;
      for (const EP2& p : pts) l.points.push_back(q.lift(p));
      if (wantLabels)
        for (const EP2& p : pts) l.labels.push_back(labelOf(p, q.points, q.lines));
      // 2D counter-clockwise is counter-clockwise about +axis: about the light's normal unless flipped
      if (d.flip) {
        std::reverse(l.points.begin(), l.points.end());
        std::reverse(l.labels.begin(), l.labels.end());
      }
      return l;
    };
    double f = 0, area = 0;
    for (const PolygonWithHoles2& part : parts) {
      VisiblePolygon vp;
      vp.outer = makeLoop(part.outer_boundary());
      if (vp.outer.points.empty()) continue;
      f += pointPolygonFormFactor(x, n, vp.outer.points);
      area += signedArea(vp.outer.points, d.normal);
      for (auto hole = part.holes_begin(); hole != part.holes_end(); ++hole) {
        VisibleLoop hl = makeLoop(*hole);
        if (hl.points.empty()) continue;
        f += pointPolygonFormFactor(x, n, hl.points);
        area += signedArea(hl.points, d.normal);
        vp.holes.push_back(std::move(hl));
      }
      if (wantLoops) result.polygons.push_back(std::move(vp));
    }
    if (wantLabels) canonicalOrder(result.polygons);
    result.formFactor = std::clamp(f, 0.0, result.unoccludedFormFactor);
    result.visibleArea = std::clamp(area, 0.0, result.frontArea);
    result.visibleFraction = result.visibleArea / result.frontArea;
  }

  /// The label of an output vertex: a point feature at exactly this position, else the crossing of the
  /// two smallest non-parallel line features through it (VertexLabel's rule). Candidates are filtered by
  /// interval boxes, then decided exactly.
  static VertexLabel labelOf(const EP2& v, const std::vector<PointFeature>& points,
                             const std::vector<LineFeature>& lines) {
    const CGAL::Bbox_2 box = v.bbox();
    const PointFeature* best = nullptr;
    for (const PointFeature& pf : points) {
      if (!samePoint(pf.p, v)) continue;
      if (!best || pf.f < best->f) best = &pf;
    }
    if (best) return VertexLabel::point(best->f);
    std::vector<const LineFeature*> through;
    for (const LineFeature& lf : lines) {
      if (overlaps(box, lf.box) && lf.s.has_on(v)) through.push_back(&lf);
    }
    std::sort(through.begin(), through.end(), [](const LineFeature* a, const LineFeature* b) { return a->f < b->f; });
    for (size_t i = 0; i < through.size(); ++i) {
      for (size_t j = i + 1; j < through.size(); ++j) {
        if (through[j]->f == through[i]->f || through[i]->s.is_degenerate() || through[j]->s.is_degenerate())
          continue;
        if (!CGAL::parallel(through[i]->s, through[j]->s)) return VertexLabel::lines(through[i]->f, through[j]->f);
      }
    }
    // Every output vertex is an input vertex or a crossing of two input segments: unreachable
    PENUMBRA_DCHECK(false, "unlabelled vertex of the visible region");
    VertexLabel unknown;
    unknown.kind = VertexLabel::Kind::kTrace;
    unknown.a = unknown.b = {FType::kOccluderTrace, -1, -1};
    return unknown;
  }
};

ExactVisibility::ExactVisibility(const Scene& scene, const RayCaster& /*caster*/)
    : m_impl(std::make_unique<Impl>(scene)) {}

ExactVisibility::~ExactVisibility() = default;

VisibleSource ExactVisibility::visibleSource(const Vec3& x, const Vec3& n, int receiver, int light,
                                             VisibleSourceDetail detail) const {
  return m_impl->query(x, n, receiver, light, detail);
}

SourceSample ExactVisibility::evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t /*seed*/) const {
  const VisibleSource v = m_impl->query(x, n, receiver, light, VisibleSourceDetail::kNumbers);
  return {v.formFactor, v.unoccludedFormFactor, v.visibleFraction};
}

ExactVisibilityStats ExactVisibility::stats() const {
  ExactVisibilityStats s;
  s.calls = m_impl->counters[0].load(std::memory_order_relaxed);
  s.none = m_impl->counters[1].load(std::memory_order_relaxed);
  s.unoccluded = m_impl->counters[2].load(std::memory_order_relaxed);
  s.umbra = m_impl->counters[3].load(std::memory_order_relaxed);
  s.exact = m_impl->counters[4].load(std::memory_order_relaxed);
  return s;
}

}  // namespace penumbra
