#include "dm/arrangement.h"

// The only translation unit of the dm module that includes CGAL (compile time ~40 s).
#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <unordered_map>

#include "geometry/tolerances.h"

namespace penumbra {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using EP2 = K::Point_2;
using SegTraits = CGAL::Arr_segment_traits_2<K>;
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<SegTraits, int>;
using Arrangement = CGAL::Arrangement_2<Traits>;

using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbb = CGAL::Constrained_triangulation_face_base_2<K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;


double dist2(const Vec2& a, const Vec2& b) { return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]); }

/// Point ids hashed into square cells of side `cell`: visits the ids in a point's cell and its eight
/// neighbours, i.e. every id within `cell` of it (and some farther).
class PointGrid {
 public:
  explicit PointGrid(double cell) : m_cell(std::max(cell, tol::kDivisionFloor)) {}
  void insert(const Vec2& p, int id) {
    const auto [cx, cy] = cellOf(p);
    m_grid[key(cx, cy)].push_back(id);
  }
  template <class Visit>
  void forEachNear(const Vec2& p, Visit&& visit) const {
    const auto [cx, cy] = cellOf(p);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = m_grid.find(key(cx + dx, cy + dy));
        if (it == m_grid.end()) continue;
        for (int id : it->second) visit(id);
      }
  }

 private:
  std::pair<int64_t, int64_t> cellOf(const Vec2& p) const {
    return {static_cast<int64_t>(std::floor(p[0] / m_cell)), static_cast<int64_t>(std::floor(p[1] / m_cell))};
  }
  static uint64_t key(int64_t x, int64_t y) { return (static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ULL) ^ static_cast<uint64_t>(y); }
  double m_cell;
  std::unordered_map<uint64_t, std::vector<int>> m_grid;
};

/// Welds end points: representatives within `weld` of each other are one point.
class PointWelder {
 public:
  explicit PointWelder(double weld) : m_weld(weld), m_grid(weld) {}
  int add(const Vec2& p) {
    int best = -1;
    double bestD = m_weld * m_weld;
    m_grid.forEachNear(p, [&](int r) {
      if (double d = dist2(points[r], p); d <= bestD) bestD = d, best = r;
    });
    if (best >= 0) {
      if (dist2(points[best], p) > 0) ++moved;
      return best;
    }
    points.push_back(p);
    m_grid.insert(p, static_cast<int>(points.size()) - 1);
    return static_cast<int>(points.size()) - 1;
  }
  std::vector<Vec2> points;
  int moved = 0;

 private:
  double m_weld;
  PointGrid m_grid;
};

/// Pieces of the arrangement's input: (welded end points, smaller first) and the generators along them.
using Pieces = std::vector<std::pair<std::pair<int, int>, std::vector<int>>>;

/// The bounding box of welded points.
struct Box2 {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  explicit Box2(const std::vector<Vec2>& pts) {
    for (const Vec2& p : pts)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
};

/// Traces along the boundary duplicate it (up to rounding, which would make slivers): drops them.
void dropTracesAlongBoundary(const std::vector<Vec2>& boundary, std::vector<DmSegment2>& segments, double weld,
                             ReceiverArrangement& out) {
  std::vector<DmSegment2> kept;
  kept.reserve(segments.size());
  auto nearLine = [&](const Vec2& p, const Vec2& a, const Vec2& b) {
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double l = std::hypot(dx, dy);
    return l > 0 && std::fabs((p[0] - a[0]) * dy - (p[1] - a[1]) * dx) / l <= weld;
  };
  for (const DmSegment2& s : segments) {
    bool along = false;
    if (s.generator >= 0)
      for (size_t i = 0; i < boundary.size() && !along; ++i) {
        const Vec2& a = boundary[i];
        const Vec2& b = boundary[(i + 1) % boundary.size()];
        along = nearLine(s.a, a, b) && nearLine(s.b, a, b);
      }
    if (!along) kept.push_back(s);
    else ++out.droppedAlongBoundary;
  }
  segments.swap(kept);
}

/// A uniform grid of about √n × √n cells over `box`, each listing the segments (welded ends `ends` into
/// `pts`) whose bounding box grown by `margin` meets it: the candidates near a point.
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<Vec2>& pts, const std::vector<std::pair<int, int>>& ends, const Box2& box, double margin)
      : m_lo{box.lo[0], box.lo[1]},
        m_grid(std::clamp(static_cast<int>(std::sqrt(static_cast<double>(ends.size()))), 1, 256)),
        m_w(std::max((box.hi[0] - box.lo[0]) / m_grid, tol::kDivisionFloor)),
        m_h(std::max((box.hi[1] - box.lo[1]) / m_grid, tol::kDivisionFloor)),
        m_cells(static_cast<size_t>(m_grid) * m_grid) {
    for (size_t s = 0; s < ends.size(); ++s) {
      const Vec2& a = pts[ends[s].first];
      const Vec2& b = pts[ends[s].second];
      const int x0 = cellX(std::min(a[0], b[0]) - margin), x1 = cellX(std::max(a[0], b[0]) + margin);
      const int y0 = cellY(std::min(a[1], b[1]) - margin), y1 = cellY(std::max(a[1], b[1]) + margin);
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) m_cells[static_cast<size_t>(x) * m_grid + y].push_back(static_cast<int>(s));
    }
  }
  /// The segments listed in q's cell
  const std::vector<int>& near(const Vec2& q) const { return m_cells[static_cast<size_t>(cellX(q[0])) * m_grid + cellY(q[1])]; }

 private:
  int cellX(double x) const { return std::clamp(static_cast<int>((x - m_lo[0]) / m_w), 0, m_grid - 1); }
  int cellY(double y) const { return std::clamp(static_cast<int>((y - m_lo[1]) / m_h), 0, m_grid - 1); }
  double m_lo[2];
  int m_grid;
  double m_w, m_h;
  std::vector<std::vector<int>> m_cells;
};

/// T-junctions: for each segment (welded ends `ends` into `pts`), the welded points within `weld` of its
/// interior, as (parameter along it, point), to be inserted into it. A uniform grid over `box`.
std::vector<std::vector<std::pair<double, int>>> tJunctions(const std::vector<Vec2>& pts,
                                                            const std::vector<std::pair<int, int>>& ends,
                                                            const Box2& box, double weld) {
  const SegmentGrid grid(pts, ends, box, weld);
  std::vector<std::vector<std::pair<double, int>>> splits(ends.size());
  for (int p = 0; p < static_cast<int>(pts.size()); ++p) {
    const Vec2& q = pts[p];
    for (int s : grid.near(q)) {
      const auto [ia, ib] = ends[s];
      if (ia == p || ib == p || ia == ib) continue;
      const Vec2& a = pts[ia];
      const Vec2& b = pts[ib];
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      const double l2 = dx * dx + dy * dy;
      const double t = ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2;
      if (t <= 0 || t >= 1) continue;
      const double ex = a[0] + t * dx - q[0], ey = a[1] + t * dy - q[1];
      if (ex * ex + ey * ey > weld * weld) continue;
      if (dist2(q, a) <= weld * weld || dist2(q, b) <= weld * weld) continue;
      splits[s].push_back({t, p});
    }
  }
  return splits;
}

/// Each segment split at its T-junctions; zero-length pieces dropped, duplicates merged (keeping every
/// generator).
Pieces splitAndMerge(const std::vector<std::pair<int, int>>& ends,
                     std::vector<std::vector<std::pair<double, int>>>& splits,
                     const std::vector<DmSegment2>& segments, ReceiverArrangement& out) {
  std::map<std::pair<int, int>, std::vector<int>> merged;
  for (size_t s = 0; s < ends.size(); ++s) {
    auto& sp = splits[s];
    out.tJunctions += static_cast<int>(sp.size());
    std::sort(sp.begin(), sp.end());
    std::vector<int> chain{ends[s].first};
    for (const auto& [t, p] : sp) chain.push_back(p);
    chain.push_back(ends[s].second);
    for (size_t k = 0; k + 1 < chain.size(); ++k) {
      int a = chain[k], b = chain[k + 1];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      auto& g = merged[{a, b}];
      if (std::find(g.begin(), g.end(), segments[s].generator) == g.end()) g.push_back(segments[s].generator);
    }
  }
  return Pieces(merged.begin(), merged.end());
}

/// Gaps between trace ends: two dangling end points (each the end of exactly one piece) within `close` of
/// each other are joined by a piece carrying both pieces' generators. Where two or three event curves
/// meet at one point in exact arithmetic (an EEE curve ending where it meets a vertex's EV event and a
/// second EEE curve begins), each is computed from its own features, to its own tolerance (EEE polylines
/// to tol::kEeeChord), so their ends can miss each other by more than the weld; a face then leaks round
/// the gap and spans both sides of both curves (stress seeds 296 and 584). A join only splits a face
/// (each side is labelled at its own point, equal neighbours merged again), so it cannot make the mesh
/// less complete.
int closeGaps(Pieces& segs, std::vector<Vec2>& pts, double close) {
  if (!(close > 0)) return 0;
  // An end that overshoots a piece it crosses (trace ends are extended past the events they end on) is
  // not a gap: joining it would only cut a sliver off
  auto side = [&](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double o = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    return (o > 0) - (o < 0);
  };
  auto crosses = [&](int i, int j) {
    const Vec2& a = pts[segs[i].first.first];
    const Vec2& b = pts[segs[i].first.second];
    const Vec2& c = pts[segs[j].first.first];
    const Vec2& d = pts[segs[j].first.second];
    const int sc = side(a, b, c), sd = side(a, b, d);
    if (sc == 0 && sd == 0) {  // collinear: they cross if they overlap along the line
      const int k = std::fabs(b[0] - a[0]) >= std::fabs(b[1] - a[1]) ? 0 : 1;
      return std::max(std::min(a[k], b[k]), std::min(c[k], d[k])) <= std::min(std::max(a[k], b[k]), std::max(c[k], d[k]));
    }
    return sc * sd <= 0 && side(c, d, a) * side(c, d, b) <= 0;
  };
  std::vector<int> degree(pts.size(), 0);
  std::vector<int> pieceOf(pts.size(), -1);
  for (size_t i = 0; i < segs.size(); ++i)
    for (int p : {segs[i].first.first, segs[i].first.second}) ++degree[p], pieceOf[p] = static_cast<int>(i);
  std::vector<int> dangling;
  for (size_t p = 0; p < pts.size(); ++p)
    if (degree[p] == 1) dangling.push_back(static_cast<int>(p));
  if (dangling.empty()) return 0;
  PointGrid endGrid(close);
  for (int p : dangling) endGrid.insert(pts[p], p);
  auto nearest = [&](int p) {
    int best = -1;
    double bestD = close * close;
    endGrid.forEachNear(pts[p], [&](int q) {
      if (q == p || pieceOf[q] == pieceOf[p]) return;
      const double d = dist2(pts[p], pts[q]);
      if (d < bestD || (d == bestD && q < best)) bestD = d, best = q;
    });
    return best;
  };
  int joined = 0;
  std::vector<char> used(pts.size(), 0);
  const size_t n = segs.size();
  for (int p : dangling) {
    if (used[p]) continue;
    const int q = nearest(p);
    if (q < 0 || used[q] || nearest(q) != p) continue;  // mutual nearest only
    if (crosses(pieceOf[p], pieceOf[q])) continue;
    used[p] = used[q] = 1;
    std::vector<int> gens = segs[pieceOf[p]].second;
    for (int g : segs[pieceOf[q]].second)
      if (std::find(gens.begin(), gens.end(), g) == gens.end()) gens.push_back(g);
    segs.push_back({{std::min(p, q), std::max(p, q)}, gens});
    ++joined;
  }
  // A dangling end within `close` of another piece's interior (an EEE curve ending where it runs into an
  // EV line it nearly follows: seed 584) is joined to that piece: a piece from the end through the
  // nearest point, continued as far again beyond it, so that the exact arrangement sees it cross
  std::vector<std::pair<int, int>> ends(n);
  for (size_t i = 0; i < n; ++i) ends[i] = segs[i].first;
  const SegmentGrid grid(pts, ends, Box2(pts), close);
  for (int p : dangling) {
    if (used[p]) continue;
    const Vec2 q = pts[p];  // a copy: pts grows below
    int best = -1;
    double bestD = close * close, bestT = 0;
    for (int i : grid.near(q)) {
      const auto [ia, ib] = ends[i];
      if (i == pieceOf[p] || ia == p || ib == p) continue;
      const Vec2& a = pts[ia];
      const Vec2& b = pts[ib];
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      const double l2 = dx * dx + dy * dy;
      if (!(l2 > 0)) continue;
      const double t = ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2;
      if (t <= 0 || t >= 1) continue;  // beyond an end: that end is a point of its own (the pass above)
      const double ex = a[0] + t * dx - q[0], ey = a[1] + t * dy - q[1];
      const double d = ex * ex + ey * ey;
      if (d < bestD && d > 0) bestD = d, best = i, bestT = t;
    }
    if (best < 0 || crosses(pieceOf[p], best)) continue;
    const Vec2& a = pts[ends[best].first];
    const Vec2& b = pts[ends[best].second];
    const Vec2 foot{a[0] + bestT * (b[0] - a[0]), a[1] + bestT * (b[1] - a[1])};
    pts.push_back({2 * foot[0] - q[0], 2 * foot[1] - q[1]});
    const int r = static_cast<int>(pts.size()) - 1;
    segs.push_back({{std::min(p, r), std::max(p, r)}, segs[pieceOf[p]].second});
    used[p] = 1;
    ++joined;
  }
  return joined;
}

/// Collinear overlapping pieces merged into elementary pieces carrying the union of their generators
/// (CGAL 5.5's aggregated insertion can assert on many collinear overlaps).
Pieces mergeCollinearOverlaps(Pieces segs, const std::vector<Vec2>& pts, const std::vector<EP2>& epts,
                              const Box2& box) {
  const double* lo = box.lo;
  const double* hi = box.hi;
  // Candidate groups: segments whose supporting lines agree in double to 1e-9 (then checked exactly)
  std::map<std::pair<int64_t, int64_t>, std::vector<int>> buckets;
  std::vector<std::pair<int64_t, int64_t>> keyOf(segs.size());
  const double scale = std::max({hi[0] - lo[0], hi[1] - lo[1], tol::kDivisionFloor});
  for (size_t i = 0; i < segs.size(); ++i) {
    const Vec2& a = pts[segs[i].first.first];
    const Vec2& b = pts[segs[i].first.second];
    double dx = b[0] - a[0], dy = b[1] - a[1];
    const double l = std::hypot(dx, dy);
    dx /= l, dy /= l;
    if (dx < 0 || (dx == 0 && dy < 0)) dx = -dx, dy = -dy;
    const double theta = std::atan2(dy, dx), c = (dx * a[1] - dy * a[0]) / scale;
    keyOf[i] = {static_cast<int64_t>(std::floor(theta * 1e8)), static_cast<int64_t>(std::floor(c * 1e8))};
    buckets[keyOf[i]].push_back(static_cast<int>(i));
  }
  std::vector<int> parent(segs.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  auto overlapExact = [&](int i, int j) {
    const EP2& a = epts[segs[i].first.first];
    const EP2& b = epts[segs[i].first.second];
    const EP2& c = epts[segs[j].first.first];
    const EP2& d = epts[segs[j].first.second];
    if (!CGAL::collinear(a, b, c) || !CGAL::collinear(a, b, d)) return false;
    // Overlap of more than a point along the common line (lexicographic order is monotone on it)
    const EP2& lo1 = CGAL::compare_xy(a, b) == CGAL::SMALLER ? a : b;
    const EP2& hi1 = &lo1 == &a ? b : a;
    const EP2& lo2 = CGAL::compare_xy(c, d) == CGAL::SMALLER ? c : d;
    const EP2& hi2 = &lo2 == &c ? d : c;
    return CGAL::compare_xy(lo1, hi2) == CGAL::SMALLER && CGAL::compare_xy(lo2, hi1) == CGAL::SMALLER;
  };
  for (size_t i = 0; i < segs.size(); ++i)
    for (int64_t dt = -1; dt <= 1; ++dt)
      for (int64_t dc = -1; dc <= 1; ++dc) {
        auto it = buckets.find({keyOf[i].first + dt, keyOf[i].second + dc});
        if (it == buckets.end()) continue;
        for (int j : it->second)
          if (j > static_cast<int>(i) && find(j) != find(static_cast<int>(i)) && overlapExact(static_cast<int>(i), j))
            parent[find(j)] = find(static_cast<int>(i));
      }
  std::map<int, std::vector<int>> groups;
  for (size_t i = 0; i < segs.size(); ++i) groups[find(static_cast<int>(i))].push_back(static_cast<int>(i));
  std::vector<std::pair<std::pair<int, int>, std::vector<int>>> out2;
  for (auto& [root, members] : groups) {
    if (members.size() == 1) {
      out2.push_back(segs[members[0]]);
      continue;
    }
    // Elementary pieces between the sorted end points of the group
    std::vector<int> ids;
    for (int m : members) ids.push_back(segs[m].first.first), ids.push_back(segs[m].first.second);
    auto less = [&](int x, int y) { return CGAL::compare_xy(epts[x], epts[y]) == CGAL::SMALLER; };
    std::sort(ids.begin(), ids.end(), less);
    ids.erase(std::unique(ids.begin(), ids.end(), [&](int x, int y) { return !less(x, y) && !less(y, x); }), ids.end());
    for (size_t k = 0; k + 1 < ids.size(); ++k) {
      std::vector<int> gens;
      for (int m : members) {
        int a = segs[m].first.first, b = segs[m].first.second;
        if (less(b, a)) std::swap(a, b);
        if (!less(ids[k], a) && !less(b, ids[k + 1]))
          for (int g : segs[m].second)
            if (std::find(gens.begin(), gens.end(), g) == gens.end()) gens.push_back(g);
      }
      if (!gens.empty()) out2.push_back({{ids[k], ids[k + 1]}, gens});
    }
  }
  segs.swap(out2);
  return segs;
}

/// The arrangement of `segs` (aggregated insertion, a sweep; the curve data is the piece's index): its
/// edges with their generators into out.edges, and as the constraints of `cdt`.
void arrange(const Pieces& segs, const std::vector<EP2>& epts, Cdt& cdt, ReceiverArrangement& out) {
  Arrangement arr;
  {
    std::vector<Traits::Curve_2> curves;
    curves.reserve(segs.size());
    for (size_t i = 0; i < segs.size(); ++i)
      curves.emplace_back(K::Segment_2(epts[segs[i].first.first], epts[segs[i].first.second]), static_cast<int>(i));
    CGAL::insert(arr, curves.begin(), curves.end());
  }
  out.vertices = static_cast<int>(arr.number_of_vertices());

  // Edges with their generators
  std::map<Arrangement::Vertex_const_handle, Cdt::Vertex_handle> cdtVertex;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) cdtVertex[v] = cdt.insert(v->point());
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    DmEdge2 edge;
    const EP2& s = e->source()->point();
    const EP2& t = e->target()->point();
    edge.a = {CGAL::to_double(s.x()), CGAL::to_double(s.y())};
    edge.b = {CGAL::to_double(t.x()), CGAL::to_double(t.y())};
    for (auto it = e->curve().data().begin(); it != e->curve().data().end(); ++it)
      for (int g : segs[*it].second)
        if (std::find(edge.generators.begin(), edge.generators.end(), g) == edge.generators.end()) edge.generators.push_back(g);
    out.edges.push_back(std::move(edge));
    cdt.insert_constraint(cdtVertex[e->source()], cdtVertex[e->target()]);
  }
}

/// Convex boundary, either orientation: p strictly on the same side of every edge.
bool insideBoundary(const std::vector<Vec2>& boundary, const EP2& p) {
  int sign = 0;
  for (size_t i = 0; i < boundary.size(); ++i) {
    const Vec2& a = boundary[i];
    const Vec2& b = boundary[(i + 1) % boundary.size()];
    const CGAL::Orientation o = CGAL::orientation(EP2(a[0], a[1]), EP2(b[0], b[1]), p);
    if (o == CGAL::COLLINEAR) return false;
    const int s = o == CGAL::LEFT_TURN ? 1 : -1;
    if (sign == 0) sign = s;
    else if (s != sign) return false;
  }
  return true;
}

Vec2 toP2(const EP2& p) { return Vec2{CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

/// The interior point of a face from its candidates (the triangles' centroids, −1, and the midpoints of
/// the edges inside it, i: the edge opposite vertex i) and its boundary edges `rim`: the candidate
/// farthest from the boundary (the oracle labels the face there; a point close to an edge, e.g. within
/// the chord tolerance of an EEE polyline in a thin face along it, may be on the wrong side of the exact
/// curve), with its clearance.
std::pair<EP2, double> farthestCandidate(const std::vector<std::pair<Cdt::Face_handle, int>>& inner,
                                         const std::vector<std::array<Vec2, 2>>& rim) {
  auto candidate = [&](const std::pair<Cdt::Face_handle, int>& c) {
    const Cdt::Face_handle h = c.first;
    if (c.second < 0) return CGAL::centroid(h->vertex(0)->point(), h->vertex(1)->point(), h->vertex(2)->point());
    return CGAL::midpoint(h->vertex(Cdt::cw(c.second))->point(), h->vertex(Cdt::ccw(c.second))->point());
  };
  auto clearance = [&](const Vec2& q) {
    double best = INFINITY;
    for (const auto& e : rim) {
      const double dx = e[1][0] - e[0][0], dy = e[1][1] - e[0][1];
      const double l2 = dx * dx + dy * dy;
      const double t = l2 > 0 ? std::clamp(((q[0] - e[0][0]) * dx + (q[1] - e[0][1]) * dy) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(e[0][0] + t * dx - q[0], e[0][1] + t * dy - q[1]));
    }
    return best;
  };
  // Bounded work on huge faces: every stride-th candidate
  constexpr size_t kMaxWork = 4000000;
  size_t stride = 1;
  while (inner.size() / stride * rim.size() > kMaxWork) stride *= 2;
  EP2 best = candidate(inner[0]);
  double bestClearance = -1;
  for (size_t k = 0; k < inner.size(); k += stride) {
    const EP2 q = candidate(inner[k]);
    const double c = clearance(toP2(q));
    if (c > bestClearance) bestClearance = c, best = q;
  }
  return {best, bestClearance};
}

/// The faces of the arrangement: connected components of `cdt`'s triangles across unconstrained edges,
/// each with its triangles, exact area and interior point; components outside the boundary are dropped.
void collectFaces(Cdt& cdt, const std::vector<Vec2>& boundary, ReceiverArrangement& out) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::vector<Cdt::Face_handle> stack;
  int component = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() >= 0) continue;
    DmFace2 face;
    K::FT area = 0;
    // The face's boundary edges (constrained) and candidate interior points: the triangles' centroids
    // and the midpoints of the edges inside the face (exact points strictly inside)
    std::vector<std::array<Vec2, 2>> rim;
    std::vector<std::pair<Cdt::Face_handle, int>> inner;  // (triangle, −1: centroid; i: edge opposite i)
    stack.assign(1, f);
    f->info() = component;
    while (!stack.empty()) {
      Cdt::Face_handle h = stack.back();
      stack.pop_back();
      const EP2& p0 = h->vertex(0)->point();
      const EP2& p1 = h->vertex(1)->point();
      const EP2& p2 = h->vertex(2)->point();
      area += CGAL::area(p0, p1, p2);
      face.triangles.push_back({toP2(p0), toP2(p1), toP2(p2)});
      inner.push_back({h, -1});
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = h->neighbor(i);
        if (cdt.is_infinite(n) || cdt.is_constrained({h, i})) {
          rim.push_back({toP2(h->vertex(Cdt::cw(i))->point()), toP2(h->vertex(Cdt::ccw(i))->point())});
          continue;
        }
        if (n->info() >= 0) continue;
        inner.push_back({h, i});
        n->info() = component;
        stack.push_back(n);
      }
    }
    ++component;
    // The interior point: the candidate farthest from the face's boundary
    const auto [best, bestClearance] = farthestCandidate(inner, rim);
    if (!insideBoundary(boundary, best)) continue;
    face.area = CGAL::to_double(area);
    // Moved off the candidate by an eighth of its clearance in a fixed generic direction (still inside:
    // no boundary edge within the clearance): on a grid scene the farthest candidate is often a face's
    // centre, which can lie exactly on a line where the structure degenerates without changing on either
    // side (a leg's top corner seen on a wall's edge in the light's plane: stress seed 453), so the
    // oracle's label there is the degenerate one and not the face's.
    face.interior = {CGAL::to_double(best.x()), CGAL::to_double(best.y())};
    if (bestClearance > 0 && std::isfinite(bestClearance)) {
      const Vec2 moved{face.interior[0] + 0.125 * bestClearance * 0.5403023058681398,
                     face.interior[1] + 0.125 * bestClearance * 0.8414709848078965};  // (cos 1, sin 1)
      if (insideBoundary(boundary, EP2(moved[0], moved[1]))) face.interior = moved;
    }
    out.faces.push_back(std::move(face));
  }
}

}  // namespace

ReceiverArrangement buildReceiverArrangement(const std::vector<Vec2>& boundary, std::vector<DmSegment2> segments,
                                             double weld, double close) {
  ReceiverArrangement out;
  // Nothing non-finite reaches the exact kernel (GMP traps on NaN/inf): such segments are dropped and
  // counted (dm_stats.json), and the completeness check then shows what they would have split
  std::erase_if(segments, [&](const DmSegment2& s) {
    const bool bad = !(std::isfinite(s.a[0]) && std::isfinite(s.a[1]) && std::isfinite(s.b[0]) && std::isfinite(s.b[1]));
    out.droppedNonFinite += bad;
    return bad;
  });
  for (size_t i = 0; i < boundary.size(); ++i) segments.push_back({boundary[i], boundary[(i + 1) % boundary.size()], -1});
  dropTracesAlongBoundary(boundary, segments, weld, out);

  // Weld end points (boundary first, so that traces snap onto the boundary's corners)
  PointWelder welder(weld);
  std::vector<std::pair<int, int>> ends;
  ends.reserve(segments.size());
  for (size_t i = 0; i < boundary.size(); ++i) welder.add(boundary[i]);
  for (const DmSegment2& s : segments) ends.push_back({welder.add(s.a), welder.add(s.b)});
  out.weldedPoints = welder.moved;
  auto& pts = welder.points;
  const Box2 box(pts);

  auto splits = tJunctions(pts, ends, box, weld);
  Pieces segs = splitAndMerge(ends, splits, segments, out);
  out.closedGaps = closeGaps(segs, pts, close);
  // Exact points
  std::vector<EP2> epts;
  epts.reserve(pts.size());
  for (const Vec2& p : pts) epts.emplace_back(p[0], p[1]);
  segs = mergeCollinearOverlaps(std::move(segs), pts, epts, box);
  out.inputSegments = static_cast<int>(segs.size());

  Cdt cdt;
  arrange(segs, epts, cdt, out);
  collectFaces(cdt, boundary, out);
  return out;
}

}  // namespace penumbra
