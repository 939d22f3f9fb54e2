// The mixed discontinuity-mesh hierarchy (see dm_hierarchy.h). The only CGAL file of this module: the
// constrained Delaunay triangulation of each receiver's shadow region.
#include "hierarchy/dm_hierarchy.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/error.h"
#include "core/timer.h"
#include "dm/discontinuity_mesh.h"
#include "geometry/clip.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"

namespace penumbra {
namespace {

using K = CGAL::Epeck;
struct VInfo {
  int id = -1;  ///< mesh vertex, once known
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_intersections_tag>;


/// A convex polygon in 2D, counter-clockwise in the frame (whatever the frame's handedness).
struct Convex {
  std::vector<Vec2> v;
  void orient() {
    if (area() < 0) std::reverse(v.begin(), v.end());
  }
  double area() const {
    double a = 0;
    for (size_t i = 0; i < v.size(); ++i) a += cross2({0, 0}, v[i], v[(i + 1) % v.size()]);
    return 0.5 * a;
  }
  /// Largest signed distance of q outside the edges (≤ 0 inside).
  double outside(const Vec2& q) const {
    double worst = -INFINITY;
    for (size_t i = 0; i < v.size(); ++i) {
      const Vec2& a = v[i];
      const Vec2& b = v[(i + 1) % v.size()];
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      worst = std::max(worst, -cross2(a, b, q) / (len > 0 ? len : 1));
    }
    return worst;
  }
};

/// True when the interiors of two convex polygons overlap by more than `tol` along every axis (separating
/// axis theorem on both polygons' edge normals): touching along an edge or at a point is no overlap.
bool overlaps(const Convex& a, const Convex& b, double tol) {
  auto separated = [&](const Convex& p, const Convex& q) {
    for (size_t i = 0; i < p.v.size(); ++i) {
      const Vec2& s = p.v[i];
      const Vec2& t = p.v[(i + 1) % p.v.size()];
      const double len = std::hypot(t[0] - s[0], t[1] - s[1]);
      if (len == 0) continue;
      // q entirely on the outer side of edge s→t (or within tol of it).
      bool allOut = true;
      for (const Vec2& x : q.v)
        if (cross2(s, t, x) / len > tol) {
          allOut = false;
          break;
        }
      if (allOut) return true;
    }
    return false;
  };
  return !separated(a, b) && !separated(b, a);
}

/// Distance from q to segment p–r.
double segmentDistance(const Vec2& p, const Vec2& r, const Vec2& q) {
  const double dx = r[0] - p[0], dy = r[1] - p[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((q[0] - p[0]) * dx + (q[1] - p[1]) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(q[0] - p[0] - t * dx, q[1] - p[1] - t * dy);
}

/// Snaps 2D points to the first point registered within `tol` (a hash grid of cell `tol`).
class Snapper {
 public:
  explicit Snapper(double tol) : m_tol(tol) {}
  void add(const Vec2& q) {
    if (m_tol > 0) m_cells[key(cell(q[0]), cell(q[1]))].push_back(q);
  }
  Vec2 snap(const Vec2& q) {
    const int64_t cx = cell(q[0]), cy = cell(q[1]);
    const Vec2* best = nullptr;
    double bestD = m_tol;
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dx = -1; dx <= 1; ++dx) {
        auto it = m_cells.find(key(cx + dx, cy + dy));
        if (it == m_cells.end()) continue;
        for (const Vec2& p : it->second) {
          const double d = std::hypot(p[0] - q[0], p[1] - q[1]);
          if (d <= bestD) bestD = d, best = &p;
        }
      }
    if (best) return *best;
    add(q);
    return q;
  }

 private:
  int64_t cell(double x) const { return static_cast<int64_t>(std::floor(x / m_tol)); }
  static uint64_t key(int64_t x, int64_t y) { return (static_cast<uint64_t>(x) << 32) ^ static_cast<uint64_t>(y & 0xffffffff); }
  double m_tol;
  std::unordered_map<uint64_t, std::vector<Vec2>> m_cells;
};

/// The 2D frame of one receiver: its discontinuity mesh's where it has one (so that the DM's edges and
/// faces need no conversion), else the same kind of frame built from the polygon.
struct Frame {
  AxisFrame axes;
  Vec3 normal;
  double offset = 0;
  Vec2 to2D(const Vec3& p) const { return axes(p); }
  Vec3 to3D(const Vec2& q) const { return axes.lift(q, normal, offset); }
};

/// A node of the initial quadtree of one receiver.
struct Cell {
  Element el;               ///< geometry (corners; the root may be a Polygon without corners)
  Convex shape;             ///< in 2D
  int depth = 0;
  std::vector<int> kids;    ///< cell indices (regular children), empty for leaves
  std::vector<int> shadow;  ///< indices of the shadow triangles overlapping it (none when wholly in umbra)
  std::vector<int> cuts;    ///< indices of the contact footprints whose outline crosses it
  std::vector<int> tris;    ///< initial triangles attached here (indices into the triangle list)
  bool isRegion = false;    ///< a depth-D cell overlapping penumbra/umbra
};

/// One initial triangle of the shadow region.
struct Tri {
  Element el;
  Convex shape;
};

/// One child to attach: an element, and the cell whose contents become its children (−1 for a leaf).
struct Item {
  Element el;
  int cell = -1;
};

class Builder {
 public:
  Builder(Mesh& mesh, const DiscontinuityMesh& dm, const DmHierarchyOptions& options, DmHierarchyStats& stats)
      : m_mesh(mesh), m_dm(dm), m_options(options), m_stats(stats) {
    if (options.contactFootprints) m_footprints3 = contactFootprints(mesh.scene(), options.contact);
  }

  /// The mixed hierarchy of polygon `poly`: an initial quadtree (1), the shadow region triangulated along
  /// the discontinuity-mesh edges and the contact footprints' outlines (2), the triangles clustered under
  /// the quadtree's cells (3). A receiver with no shadow and no footprint, or wholly in umbra without
  /// one, is subdivided as a plain quadtree root.
  void receiver(int poly) {
    const int root = m_mesh.root(poly);
    const DmReceiver* frame = gatherShadow(poly);
    const bool hasFootprints = !m_footprints3.empty() && !m_footprints3[poly].empty();
    if (m_shadow.empty() && !hasFootprints) {
      if (m_mesh.element(root).shape == ElementShape::Polygon) m_mesh.subdivide(root);
      return;
    }
    const Polygon& polygon = m_mesh.scene().polygons[poly];
    if (frame) m_frame = {frame->frame, frame->normal, frame->offset};
    else m_frame = {AxisFrame::unoriented(polygon.normal), polygon.normal, dot(polygon.normal, polygon.vertices[0])};
    gatherFootprints(poly);
    m_poly = poly;
    ++m_stats.receivers;
    const double rootArea = m_mesh.element(root).area;
    auto depthFor = [&](double factor) {
      int d = 0;
      while (d < 12 && rootArea / std::pow(4.0, d + 1) >= factor * m_mesh.minArea()) ++d;
      return d;
    };
    int depth = m_options.maxDepth;
    if (depth < 0) depth = depthFor(m_options.cellAreaFactor);
    m_maxDepth = depth;
    m_footprintDepth = std::min(depth, depthFor(m_options.footprintCellFactor));
    m_stats.maxDepth = std::max(m_stats.maxDepth, depth);
    if (!initialQuadtree(root)) {  // nothing to follow: wholly in umbra, no footprint's outline crosses it
      --m_stats.receivers;
      if (m_mesh.element(root).shape == ElementShape::Polygon) m_mesh.subdivide(root);
      return;
    }
    CDT cdt;
    constrainShadowRegion(poly, cdt);
    addRegionTriangles(poly, rootArea, cdt);
    clusterTriangles();
    std::vector<Item> top = items(0);
    PENUMBRA_CHECK(!top.empty(), "mixed hierarchy: a receiver with shadows got no elements");
    if (marks() && !m_cells[0].cuts.empty()) m_mesh.markStraddling(root, marksSources());
    emit(root, std::move(top));
    if (m_options.footprintLinks == DmHierarchyOptions::FootprintLinks::kPower) hiddenShares(root);
  }

 private:
  /// Fills m_shadow and m_umbra with the shadow triangles of every light's discontinuity mesh on polygon
  /// `poly` (oriented in the 2D frame); returns the receiver whose 2D frame they are in (null when none).
  const DmReceiver* gatherShadow(int poly) {
    m_shadow.clear();
    m_umbra.clear();
    const DmReceiver* frame = nullptr;
    for (const DmLight& l : m_dm.lights()) {
      const int r = l.receiverOf[poly];
      if (r < 0) continue;
      const DmReceiver& rec = l.receivers[r];
      if (frame && frame->frame.drop != rec.frame.drop) continue;  // the same polygon has the same frame
      frame = frame ? frame : &rec;
      for (const DmFace& f : rec.faces) {
        if (f.shade == DmShade::kLit) continue;
        for (const auto& t : f.triangles) {
          Convex c{{t[0], t[1], t[2]}};
          c.orient();
          m_shadow.push_back(c);
          m_umbra.push_back(f.shade == DmShade::kUmbra);
        }
      }
    }
    return frame;
  }

  /// The contact footprints on polygon `poly` in the 2D frame (m_footprints), counted in the stats.
  void gatherFootprints(int poly) {
    m_footprints.clear();
    if (m_footprints3.empty()) return;
    for (const std::vector<Vec3>& f : m_footprints3[poly]) {
      Convex c;
      for (const Vec3& v : f) c.v.push_back(m_frame.to2D(v));
      c.orient();
      m_footprints.push_back(std::move(c));
    }
    m_stats.footprints += static_cast<int>(m_footprints.size());
  }

  /// True when the outline of footprint f crosses cell shape s: their interiors overlap (by more than
  /// m_tol) and s is not wholly inside f.
  bool crosses(const Convex& s, int f) const {
    const Convex& fp = m_footprints[f];
    if (!overlaps(s, fp, m_tol)) return false;
    for (const Vec2& q : s.v)
      if (fp.outside(q) > m_tol) return true;
    return false;
  }

  bool marks() const { return m_options.footprintLinks != DmHierarchyOptions::FootprintLinks::kNone; }
  bool marksSources() const {
    return m_options.footprintLinks == DmHierarchyOptions::FootprintLinks::kBoth ||
           m_options.footprintLinks == DmHierarchyOptions::FootprintLinks::kPower;
  }

  /// The hidden share of every straddling element under `e` (Mesh::setHiddenShare): the area of its
  /// leaves inside a footprint (a leaf straddles none, so its centroid says which side it is on) over its
  /// own; returns the hidden area under e.
  double hiddenShares(int e) {
    const Element& el = m_mesh.element(e);
    if (el.isLeaf()) {
      const Vec2 c = m_frame.to2D(el.centroid);
      for (const Convex& f : m_footprints)
        if (f.outside(c) <= 0) return el.area;
      return 0;
    }
    double hidden = 0;
    for (int k = 0; k < el.childCount; ++k) hidden += hiddenShares(el.firstChild + k);
    if (m_mesh.straddlesAsSource(e)) m_mesh.setHiddenShare(e, el.area > 0 ? hidden / el.area : 0);
    return hidden;
  }

  /// A cell the hierarchy must follow: shadows (other than a whole umbra) or a footprint's outline.
  bool featured(const Cell& c) const { return !c.shadow.empty() || !c.cuts.empty(); }

  /// 1. The initial quadtree of the root, split down to m_maxDepth where shadow triangles overlap it (and
  /// to m_footprintDepth where only a footprint's outline crosses it); false (and no cells) when the
  /// shadow covers the whole receiver in umbra and no footprint's outline crosses it.
  bool initialQuadtree(int root) {
    m_cells.clear();
    m_tris.clear();
    m_pending.clear();
    Cell rc;
    rc.el = m_mesh.element(root);
    for (const Vec3& v : m_mesh.cornerPositions(root)) rc.shape.v.push_back(m_frame.to2D(v));
    rc.shape.orient();
    m_extent = std::sqrt(std::fabs(rc.shape.area()));
    m_tol = tol::kCellClip * m_extent;
    for (int i = 0; i < static_cast<int>(m_shadow.size()); ++i) rc.shadow.push_back(i);
    if (wholeUmbra(rc)) rc.shadow.clear();
    for (int f = 0; f < static_cast<int>(m_footprints.size()); ++f)
      if (crosses(rc.shape, f)) rc.cuts.push_back(f);
    if (!featured(rc)) return false;
    m_cells.push_back(rc);
    split(0);
    return true;
  }

  /// 2. The shadow region's outline (the boundary edges of the region cells, or the polygon's own outline
  /// at depth 0) and the discontinuity mesh's meshing edges, snapped, as constraints of `cdt`.
  void constrainShadowRegion(int poly, CDT& cdt) {
    const Scene& scene = m_mesh.scene();
    std::map<std::pair<int, int>, int> directed;  // (from, to) → count
    std::vector<int> regionCells;
    for (int c = 0; c < static_cast<int>(m_cells.size()); ++c)
      if (m_cells[c].isRegion) regionCells.push_back(c);
    m_stats.regionCells += static_cast<int>(regionCells.size());
    std::vector<std::pair<int, int>> boundary;
    for (int c : regionCells) {
      const Element& el = m_cells[c].el;
      if (el.cornerCount == 0) continue;  // the unsplit polygon root (D = 0): its polygon is the boundary
      for (int k = 0; k < el.cornerCount; ++k) directed[{el.corners[k], el.corners[(k + 1) % el.cornerCount]}]++;
    }
    for (const auto& [e, n] : directed)
      if (!directed.count({e.second, e.first})) boundary.push_back(e);
    std::map<int, CDT::Vertex_handle> handleOf;
    auto vertexHandle = [&](int v) {
      auto it = handleOf.find(v);
      if (it != handleOf.end()) return it->second;
      const Vec2 q = m_frame.to2D(m_mesh.vertex(v));
      CDT::Vertex_handle h = cdt.insert(K::Point_2(q[0], q[1]));
      h->info().id = v;
      handleOf.emplace(v, h);
      return h;
    };
    if (m_cells[0].isRegion && m_cells[0].el.cornerCount == 0) {
      // D = 0 on a Polygon root: the polygon's own outline (new vertices, as the fan would make).
      std::vector<CDT::Vertex_handle> ring;
      for (const Vec3& v : scene.polygons[poly].vertices) {
        const Vec2 q = m_frame.to2D(v);
        CDT::Vertex_handle h = cdt.insert(K::Point_2(q[0], q[1]));
        h->info().id = m_mesh.addVertex(v);
        ring.push_back(h);
      }
      for (size_t k = 0; k < ring.size(); ++k) cdt.insert_constraint(ring[k], ring[(k + 1) % ring.size()]);
    }
    for (const auto& [a, b] : boundary) cdt.insert_constraint(vertexHandle(a), vertexHandle(b));
    // Meshing edges with their end points snapped together (and onto the region's corners) within
    // `snapTolerance` × √A_ε: features closer than that are one vertex of the hierarchy.
    const double snap = m_options.snapTolerance * std::sqrt(m_mesh.minArea());
    Snapper snapper(snap);
    for (const auto& [v, h] : handleOf) {
      const Vec2 q = m_frame.to2D(m_mesh.vertex(v));
      snapper.add(q);
    }
    // The contact footprints' outlines, as they are (exact to rounding: no element may straddle one); the
    // meshing edges snap onto their corners, and those lying along an outline (the DM's contact edges
    // where the footprint's edge sees the light) are left to it.
    std::vector<std::pair<Vec2, Vec2>> outlines;
    for (const Convex& f : m_footprints)
      for (size_t k = 0; k < f.v.size(); ++k) {
        outlines.push_back({f.v[k], f.v[(k + 1) % f.v.size()]});
        snapper.add(f.v[k]);
        cdt.insert_constraint(K::Point_2(f.v[k][0], f.v[k][1]),
                              K::Point_2(f.v[(k + 1) % f.v.size()][0], f.v[(k + 1) % f.v.size()][1]));
      }
    // along an outline: both end points on one of its edges to the mesh's collinearity tolerance (not
    // the snap distance: a penumbra boundary a few mm beside the footprint, the shadow of a keyboard's
    // edge, must stay)
    const double along = tol::kMeshCollinear * m_extent;
    auto onOutline = [&](const Vec2& a, const Vec2& b) {
      for (const auto& [p, q] : outlines)
        if (segmentDistance(p, q, a) <= along && segmentDistance(p, q, b) <= along) return true;
      return false;
    };
    // The edges the outlines replace, as traced, for the outline vertices' direct light (Mesh::directProbe)
    std::vector<Vec3> replaced;
    for (auto [a, b] : meshingEdges(poly)) {
      const Vec2 a0 = a, b0 = b;
      if (snap > 0) {
        a = snapper.snap(a);
        b = snapper.snap(b);
        if (a == b) continue;
      }
      if (!outlines.empty() && onOutline(a, b)) {
        replaced.push_back(m_frame.to3D(a0));
        replaced.push_back(m_frame.to3D(b0));
        continue;
      }
      cdt.insert_constraint(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]));
    }
    if (!outlines.empty()) m_mesh.setFootprints(poly, m_footprints3[poly], std::move(replaced), snap);
  }

  /// The triangles of `cdt` inside the shadow region become elements (slivers below kMinTriangleArea ×
  /// the root's area dropped and counted), in m_tris.
  void addRegionTriangles(int poly, double rootArea, CDT& cdt) {
    const Scene& scene = m_mesh.scene();
    const Vec3 normal = scene.polygons[poly].normal;
    const double minTriangleArea = tol::kMinTriangleArea * rootArea;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      std::array<Vec2, 3> p;
      for (int k = 0; k < 3; ++k) {
        const K::Point_2& q = f->vertex(k)->point();
        p[k] = {CGAL::to_double(q.x()), CGAL::to_double(q.y())};
      }
      const Vec2 centre{(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3};
      if (!inRegion(centre)) continue;
      Element t;
      t.shape = ElementShape::Triangle;
      t.cornerCount = 3;
      for (int k = 0; k < 3; ++k) {
        VInfo& info = f->vertex(k)->info();
        if (info.id < 0) info.id = m_mesh.addVertex(m_frame.to3D(p[k]));
        t.corners[k] = info.id;
      }
      const Vec3 a = m_mesh.vertex(t.corners[0]), b = m_mesh.vertex(t.corners[1]), c = m_mesh.vertex(t.corners[2]);
      if (dot(cross(b - a, c - a), normal) < 0) std::swap(t.corners[1], t.corners[2]);
      m_mesh.finish(t);
      if (!(t.area > minTriangleArea)) {
        ++m_stats.slivers;
        m_stats.sliverArea += t.area;
        continue;
      }
      bool shadowed = false;
      for (size_t l = 0; l < m_dm.lights().size() && !shadowed; ++l) {
        const DmFace* face = m_dm.locate(t.centroid, poly, m_dm.lights()[l].light);
        shadowed = face && face->shade != DmShade::kLit;
      }
      t.origin = shadowed ? ElementOrigin::DmFace : ElementOrigin::Fill;
      ++(shadowed ? m_stats.dmTriangles : m_stats.fillTriangles);
      for (int k = 0; k < 3; ++k) m_mesh.markDmVertex(t.corners[k]);
      Tri tri{t, Convex{{p[0], p[1], p[2]}}};
      tri.shape.orient();
      m_tris.push_back(tri);
    }
  }

  /// 3. Clustering: each triangle to the deepest shadow cell wholly containing it.
  void clusterTriangles() {
    for (int t = 0; t < static_cast<int>(m_tris.size()); ++t) {
      int c = 0;
      for (;;) {
        int next = -1;
        for (int k : m_cells[c].kids) {
          if (!featured(m_cells[k])) continue;
          const Convex& s = m_cells[k].shape;
          const double slack = tol::kCellTouch * std::sqrt(std::fabs(s.area()));
          bool inside = true;
          for (const Vec2& q : m_tris[t].shape.v) inside = inside && s.outside(q) <= slack;
          if (inside) {
            next = k;
            break;
          }
        }
        if (next < 0) break;
        c = next;
      }
      m_cells[c].tris.push_back(t);
    }
  }

  void split(int c) {
    const bool outlineOnly = m_cells[c].shadow.empty();  // crossed by a footprint's outline, no penumbra
    if (m_cells[c].depth >= (outlineOnly ? m_footprintDepth : m_maxDepth)) {
      m_cells[c].isRegion = true;
      if (outlineOnly) ++m_stats.footprintCells;
      return;
    }
    std::vector<Element> kids = m_mesh.regularChildren(m_cells[c].el);
    for (Element& k : kids) {
      Cell kc;
      kc.el = k;
      kc.depth = m_cells[c].depth + 1;
      for (const Vec3& v : cornersOf(k)) kc.shape.v.push_back(m_frame.to2D(v));
      kc.shape.orient();
      for (int s : m_cells[c].shadow)
        if (overlaps(kc.shape, m_shadow[s], m_tol)) kc.shadow.push_back(s);
      if (wholeUmbra(kc)) kc.shadow.clear();  // one shade all over: a quadtree leaf, like a lit one
      for (int f : m_cells[c].cuts)
        if (crosses(kc.shape, f)) kc.cuts.push_back(f);
      const int id = static_cast<int>(m_cells.size());
      m_cells.push_back(kc);
      m_cells[c].kids.push_back(id);
    }
    for (int k : std::vector<int>(m_cells[c].kids))
      if (featured(m_cells[k])) split(k);
  }

  /// The discontinuity-mesh edges the hierarchy follows, for every light: those with penumbra on a side
  /// (lit|lit and umbra|umbra edges carry no discontinuity; the receiver's outline is the cells'), with the
  /// EEE polylines simplified (Douglas–Peucker) to `eeeTolerance` × √A_ε: the DM traces its conics to
  /// 1e-6 of the scene, far finer than any element, and meshing them at that resolution would give tens
  /// of thousands of sliver triangles. The backprojections do not depend on this: they are evaluated at
  /// every point by point location in the full discontinuity mesh.
  std::vector<std::pair<Vec2, Vec2>> meshingEdges(int poly) {
    std::vector<std::pair<Vec2, Vec2>> out;
    const double tol = m_options.eeeTolerance * std::sqrt(m_mesh.minArea());
    for (const DmLight& l : m_dm.lights()) {
      const int r = l.receiverOf[poly];
      if (r < 0) continue;
      const DmReceiver& rec = l.receivers[r];
      auto shadeAt = [&](const Vec2& q) {
        const int f = rec.locate(q);
        return f < 0 ? -1 : static_cast<int>(rec.faces[f].shade);
      };
      // Kept edges; EEE-only ones grouped by their generator set into chains.
      std::map<std::vector<int>, std::vector<std::pair<Vec2, Vec2>>> eee;
      std::map<Vec2, int> degree;  // kept edges at each end point (all kinds)
      for (const DmEdge2& e : rec.edges) {
        bool boundaryOnly = true, allEee = true;
        for (int g : e.generators) {
          boundaryOnly = boundaryOnly && g < 0;
          allEee = allEee && g >= 0 && l.events.generators[g].type == DmEventType::kEEE;
        }
        if (boundaryOnly) continue;
        const double dx = e.b[0] - e.a[0], dy = e.b[1] - e.a[1];
        const double len = std::hypot(dx, dy);
        if (len == 0) continue;
        const double d = tol::kShadeProbe * len;
        const Vec2 m{0.5 * (e.a[0] + e.b[0]), 0.5 * (e.a[1] + e.b[1])};
        const int left = shadeAt({m[0] - dy / len * d, m[1] + dx / len * d});
        const int right = shadeAt({m[0] + dy / len * d, m[1] - dx / len * d});
        const int lit = static_cast<int>(DmShade::kLit), umbra = static_cast<int>(DmShade::kUmbra);
        if (left == right && (left == lit || left == umbra)) continue;
        degree[e.a]++;
        degree[e.b]++;
        if (allEee && tol > 0) eee[e.generators].push_back({e.a, e.b});
        else out.push_back({e.a, e.b});
      }
      // EEE chains: walk from pinned ends (degree ≠ 2 or a meeting with any other kept edge) and simplify.
      for (auto& [gens, pieces] : eee) {
        std::map<Vec2, std::vector<int>> at;
        for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
          at[pieces[i].first].push_back(i);
          at[pieces[i].second].push_back(i);
        }
        auto pinned = [&](const Vec2& q) { return at[q].size() != 2 || degree[q] != 2; };
        std::vector<char> used(pieces.size(), 0);
        auto walk = [&](Vec2 start, int first) {
          std::vector<Vec2> chain{start};
          int i = first;
          Vec2 cur = start;
          while (i >= 0 && !used[i]) {
            used[i] = 1;
            cur = pieces[i].first == cur ? pieces[i].second : pieces[i].first;
            chain.push_back(cur);
            if (pinned(cur) || cur == start) break;
            int next = -1;
            for (int j : at[cur])
              if (!used[j]) next = j;
            i = next;
          }
          for (const auto& [a, b] : simplify(chain, tol)) out.push_back({a, b});
        };
        for (const auto& [q, list] : at)
          if (pinned(q))
            for (int i : list)
              if (!used[i]) walk(q, i);
        for (int i = 0; i < static_cast<int>(pieces.size()); ++i)  // closed loops
          if (!used[i]) walk(pieces[i].first, i);
      }
    }
    return out;
  }

  /// Douglas–Peucker: the chords of `chain` (end points kept) within `tol` of it.
  static std::vector<std::pair<Vec2, Vec2>> simplify(const std::vector<Vec2>& chain, double tol) {
    std::vector<std::pair<Vec2, Vec2>> out;
    auto rec = [&](auto&& self, size_t i, size_t j) -> void {
      const Vec2& a = chain[i];
      const Vec2& b = chain[j];
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      double worst = 0;
      size_t at = i;
      for (size_t k = i + 1; k < j; ++k) {
        const double d = len > 0 ? std::fabs(cross2(a, b, chain[k])) / len
                                 : std::hypot(chain[k][0] - a[0], chain[k][1] - a[1]);
        if (d > worst) worst = d, at = k;
      }
      if (worst > tol && at > i) {
        self(self, i, at);
        self(self, at, j);
      } else if (a != b) {
        out.push_back({a, b});
      } else if (j > i + 1) {  // a closed loop: split in two halves
        self(self, i, (i + j) / 2);
        self(self, (i + j) / 2, j);
      }
    };
    if (chain.size() >= 2) rec(rec, 0, chain.size() - 1);
    return out;
  }

  /// True when cell c overlaps only umbra triangles and they cover it (to rounding): nothing varies in it.
  bool wholeUmbra(const Cell& c) const {
    double covered = 0;
    for (int s : c.shadow) {
      if (!m_umbra[s]) return false;
      covered += clippedArea(m_shadow[s], c.shape);
    }
    const double area = c.shape.area();
    return !c.shadow.empty() && std::fabs(covered - area) <= tol::kAreaSum * area;
  }

  /// Area of convex `a` ∩ convex `b`: `a` clipped by each edge of `b` (geometry/clip.h).
  static double clippedArea(const Convex& a, const Convex& b) {
    std::vector<Vec2> poly = a.v;
    for (size_t i = 0; i < b.v.size() && !poly.empty(); ++i) {
      const Vec2& s = b.v[i];
      const Vec2& t = b.v[(i + 1) % b.v.size()];
      poly = clipLoopToHalfSpace(poly, [&](const Vec2& p) { return cross2(s, t, p); });
    }
    return poly.size() >= 3 ? Convex{poly}.area() : 0.0;
  }

  std::vector<Vec3> cornersOf(const Element& e) const {
    std::vector<Vec3> out;
    for (int k = 0; k < e.cornerCount; ++k) out.push_back(m_mesh.vertex(e.corners[k]));
    return out;
  }

  /// True when 2D point q lies in a region cell (descending the quadtree to the cell that contains it).
  bool inRegion(const Vec2& q) const {
    int c = 0;
    for (;;) {
      const Cell& cell = m_cells[c];
      if (cell.isRegion) return true;
      if (cell.kids.empty()) return false;
      int best = -1;
      double bestOut = INFINITY;
      for (int k : cell.kids) {
        const double o = m_cells[k].shape.outside(q);
        if (o < bestOut) {
          bestOut = o;
          best = k;
        }
        if (o <= 0) break;
      }
      c = best;
    }
  }

  /// The children of cell c: its lit children as leaves, its shadow children as described by describe(),
  /// and the triangles attached to it.
  std::vector<Item> items(int c) {
    std::vector<Item> out;
    for (int k : m_cells[c].kids) {
      if (!featured(m_cells[k])) {
        out.push_back({m_cells[k].el, -1});
        ++m_stats.litLeaves;
      } else if (auto it = describe(k); it.el.area > 0) {
        out.push_back(it);
      }
    }
    for (int t : m_cells[c].tris) out.push_back({m_tris[t].el, -1});
    return out;
  }

  /// A shadow cell as one child: its own quad/triangle when its contents cover it exactly, else a cluster
  /// of them, or its single content; an empty item (area 0) when nothing lies under it.
  Item describe(int c) {
    std::vector<Item> contents = items(c);
    m_pending.emplace(c, contents);
    double covered = 0;
    Vec3 moment;
    for (const Item& it : contents) {
      covered += it.el.area;
      moment += it.el.centroid * it.el.area;
    }
    if (contents.empty()) return {Element{}, -1};
    const double cellArea = m_cells[c].el.area;
    if (std::fabs(covered - cellArea) <= tol::kAreaSum * cellArea) return {m_cells[c].el, c};
    if (contents.size() == 1) return contents[0];
    Element cl;
    cl.shape = ElementShape::Cluster;
    cl.origin = ElementOrigin::Cluster;
    cl.area = covered;
    cl.centroid = moment / covered;
    ++m_stats.clusters;
    return {cl, c};
  }

  /// Attaches `kids` under element e, then each kid's own contents under it.
  void emit(int e, std::vector<Item> kids) {
    std::vector<Element> els;
    for (const Item& it : kids) els.push_back(it.el);
    const int first = m_mesh.attachChildren(e, els);
    for (size_t k = 0; k < kids.size(); ++k) {
      if (kids[k].cell < 0) continue;
      if (marks() && !m_cells[kids[k].cell].cuts.empty())
        m_mesh.markStraddling(first + static_cast<int>(k), marksSources());
      std::vector<Item> sub = std::move(m_pending.at(kids[k].cell));  // emitted once; nested cells stay
      if (kids[k].el.shape == ElementShape::Cluster) m_mesh.setOutline(first + static_cast<int>(k), hull(sub));
      emit(first + static_cast<int>(k), std::move(sub));
    }
  }

  /// Convex hull (vertex ids, counter-clockwise about the polygon's normal) of the corners of everything
  /// under `its`.
  std::vector<int> hull(const std::vector<Item>& its) {
    std::vector<int> ids;
    auto collect = [&](auto&& self, const std::vector<Item>& list) -> void {
      for (const Item& it : list) {
        for (int k = 0; k < it.el.cornerCount; ++k) ids.push_back(it.el.corners[k]);
        if (it.cell >= 0 && it.el.cornerCount == 0) self(self, m_pending.at(it.cell));
      }
    };
    collect(collect, its);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<std::pair<Vec2, int>> pts;
    for (int v : ids) pts.push_back({m_frame.to2D(m_mesh.vertex(v)), v});
    std::sort(pts.begin(), pts.end());
    if (pts.size() < 3) return ids;
    std::vector<std::pair<Vec2, int>> h(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && cross2(h[k - 2].first, h[k - 1].first, pts[i].first) <= 0) --k;
      h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && cross2(h[k - 2].first, h[k - 1].first, pts[i - 1].first) <= 0) --k;
      h[k++] = pts[i - 1];
    }
    h.resize(k - 1);
    std::vector<int> out;
    for (const auto& p : h) out.push_back(p.second);
    // Counter-clockwise about the polygon's normal, like every element's corners (the 2D frame may be
    // mirrored with respect to it).
    if (out.size() >= 3) {
      Vec3 n;
      const Vec3& o = m_mesh.vertex(out[0]);
      for (size_t i = 1; i + 1 < out.size(); ++i) n += cross(m_mesh.vertex(out[i]) - o, m_mesh.vertex(out[i + 1]) - o);
      if (dot(n, m_mesh.scene().polygons[m_mesh.element(m_mesh.root(m_poly)).polygon].normal) < 0)
        std::reverse(out.begin(), out.end());
    }
    return out;
  }

  Mesh& m_mesh;
  const DiscontinuityMesh& m_dm;
  const DmHierarchyOptions& m_options;
  DmHierarchyStats& m_stats;
  Frame m_frame;
  int m_maxDepth = 0;
  int m_footprintDepth = 0;
  int m_poly = -1;
  double m_tol = 0;
  double m_extent = 0;  ///< √ of the receiver's area
  std::vector<Convex> m_shadow;
  std::vector<char> m_umbra;  ///< per shadow triangle: in an umbra face
  std::vector<std::vector<std::vector<Vec3>>> m_footprints3;  ///< per polygon: its contact footprints (3D)
  std::vector<Convex> m_footprints;  ///< the current receiver's, in its 2D frame
  std::vector<Cell> m_cells;
  std::vector<Tri> m_tris;
  std::map<int, std::vector<Item>> m_pending;  ///< per described cell: its contents
};

}  // namespace

DmHierarchyStats buildDmHierarchy(Mesh& mesh, const DiscontinuityMesh& dm, const DmHierarchyOptions& options) {
  Timer timer;
  PENUMBRA_CHECK(mesh.elementCount() == mesh.rootCount(), "buildDmHierarchy needs a mesh with roots only");
  DmHierarchyStats stats;
  Builder builder(mesh, dm, options, stats);
  for (int poly = 0; poly < mesh.rootCount(); ++poly) builder.receiver(poly);
  stats.seconds = timer.seconds();
  return stats;
}

}  // namespace penumbra
