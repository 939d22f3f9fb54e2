#include "hierarchy/mesh.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "geometry/form_factor.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"
#include "geometry/vec2.h"

namespace penumbra {

Mesh Mesh::fromScene(const Scene& scene, double minArea, bool fanPolygons) {
  Mesh mesh;
  mesh.m_scene = &scene;
  mesh.m_minArea = minArea;
  mesh.m_roots.reserve(scene.polygons.size());
  for (int i = 0; i < static_cast<int>(scene.polygons.size()); ++i) {
    const Polygon& poly = scene.polygons[i];
    Element e;
    e.polygon = i;
    const int n = static_cast<int>(poly.vertices.size());
    e.shape = n == 3 ? ElementShape::Triangle : (n == 4 ? ElementShape::Quad : ElementShape::Polygon);
    if (e.shape != ElementShape::Polygon) {
      e.cornerCount = static_cast<uint8_t>(n);
      for (int k = 0; k < n; ++k) e.corners[k] = mesh.addVertex(poly.vertices[k]);
      mesh.finishElement(e);
    } else {
      e.area = poly.area;
      e.centroid = polygonCentroid(poly.vertices);
    }
    mesh.m_roots.push_back(mesh.addElement(e));
    // Polygons with more than 4 vertices are split into their triangle fan at once, so every leaf has
    // corners to interpolate over.
    if (e.shape == ElementShape::Polygon && fanPolygons) mesh.subdivide(mesh.m_roots.back());
  }
  return mesh;
}

int Mesh::addVertex(const Vec3& p) {
  m_vertices.push_back(p);
  return static_cast<int>(m_vertices.size()) - 1;
}

int Mesh::midpoint(int a, int b) {
  const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
  auto it = m_midpoints.find(key);
  if (it != m_midpoints.end()) return it->second;
  const int v = addVertex((m_vertices[a] + m_vertices[b]) * 0.5);
  m_midpoints.emplace(key, v);
  return v;
}

double Mesh::pointFormFactor(const Vec3& x, const Vec3& n, int e) const {
  const Element& el = m_elements[e];
  const Polygon& poly = m_scene->polygons[el.polygon];
  if (dot(poly.normal, x - poly.vertices[0]) <= 0) return 0;  // behind the element: it does not face x
  if (el.cornerCount == 0) {
    double f = 0;
    for (int c = el.firstChild; c < el.firstChild + el.childCount; ++c) f += pointFormFactor(x, n, c);
    return f;
  }
  std::array<Vec3, 4> c;
  for (int k = 0; k < el.cornerCount; ++k) c[k] = m_vertices[el.corners[k]];
  return std::max(0.0, pointPolygonFormFactorClipped(x, n, std::span<const Vec3>(c.data(), el.cornerCount)));
}

int Mesh::findMidpoint(int a, int b) const {
  const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
  auto it = m_midpoints.find(key);
  return it == m_midpoints.end() ? -1 : it->second;
}

int Mesh::addElement(Element e) {
  m_elements.push_back(e);
  return static_cast<int>(m_elements.size()) - 1;
}

void Mesh::finishElement(Element& e) const {
  std::vector<Vec3> c;
  for (int k = 0; k < e.cornerCount; ++k) c.push_back(m_vertices[e.corners[k]]);
  e.area = polygonArea(c);
  e.centroid = polygonCentroid(c);
}

std::span<const Element> Mesh::childElements(int e) const {
  const Element& el = m_elements[e];
  if (el.childCount == 0) return {};
  return std::span<const Element>(m_elements.data() + el.firstChild, el.childCount);
}

std::vector<int> Mesh::children(int e) const {
  const Element& el = m_elements[e];
  std::vector<int> out(el.childCount);
  for (int k = 0; k < el.childCount; ++k) out[k] = el.firstChild + k;
  return out;
}

bool Mesh::canSubdivide(int e) const {
  const Element& el = m_elements[e];
  if (el.childCount > 0) return true;
  if (el.shape == ElementShape::Cluster) return false;
  return el.area >= 4 * m_minArea;
}

std::vector<Element> Mesh::regularChildren(const Element& parent) {
  std::vector<Element> kids;
  auto child = [&](std::initializer_list<int> corners) {
    Element c;
    c.polygon = parent.polygon;
    c.cornerCount = static_cast<uint8_t>(corners.size());
    c.shape = corners.size() == 3 ? ElementShape::Triangle : ElementShape::Quad;
    int k = 0;
    for (int v : corners) c.corners[k++] = v;
    finishElement(c);
    kids.push_back(c);
  };
  // Split: quads by midpoints and centre, triangles by edge midpoints, polygons into a centroid fan.
  if (parent.shape == ElementShape::Quad) {
    const auto& c = parent.corners;
    int m01 = midpoint(c[0], c[1]), m12 = midpoint(c[1], c[2]), m23 = midpoint(c[2], c[3]),
        m30 = midpoint(c[3], c[0]);
    int centre = addVertex((m_vertices[c[0]] + m_vertices[c[1]] + m_vertices[c[2]] + m_vertices[c[3]]) * 0.25);
    child({c[0], m01, centre, m30});
    child({m01, c[1], m12, centre});
    child({centre, m12, c[2], m23});
    child({m30, centre, m23, c[3]});
  } else if (parent.shape == ElementShape::Triangle) {
    const auto& c = parent.corners;
    int m01 = midpoint(c[0], c[1]), m12 = midpoint(c[1], c[2]), m20 = midpoint(c[2], c[0]);
    child({c[0], m01, m20});
    child({m01, c[1], m12});
    child({m20, m12, c[2]});
    child({m01, m12, m20});
  } else {
    PENUMBRA_CHECK(parent.shape == ElementShape::Polygon, "a cluster has no regular split");
    const Polygon& poly = m_scene->polygons[parent.polygon];
    const int n = static_cast<int>(poly.vertices.size());
    std::vector<int> ring(n);
    for (int k = 0; k < n; ++k) ring[k] = addVertex(poly.vertices[k]);
    int centre = addVertex(parent.centroid);
    for (int k = 0; k < n; ++k) child({centre, ring[k], ring[(k + 1) % n]});
  }
  return kids;
}

int Mesh::attachChildren(int e, std::vector<Element> kids) {
  PENUMBRA_CHECK(m_elements[e].childCount == 0, "attachChildren: the element already has children");
  PENUMBRA_CHECK(!kids.empty(), "attachChildren: no children");
  const int first = static_cast<int>(m_elements.size());
  const Element parent = m_elements[e];
  for (Element& k : kids) {
    k.parent = e;
    k.depth = parent.depth + 1;
    k.polygon = parent.polygon;
    k.firstChild = -1;
    k.childCount = 0;
    m_elements.push_back(k);
  }
  m_elements[e].firstChild = first;
  m_elements[e].childCount = static_cast<int>(kids.size());
  return first;
}

void Mesh::setFootprints(int polygon, std::vector<std::vector<Vec3>> outlines, std::vector<Vec3> replaced, double offset) {
  if (outlines.empty() || replaced.empty() || !(offset > 0)) return;
  m_footprints[polygon] = {std::move(outlines), std::move(replaced), offset};
}

Vec3 Mesh::directProbe(int v, int polygon) const {
  const Vec3& x = m_vertices[v];
  const auto it = m_footprints.find(polygon);
  if (it == m_footprints.end()) return x;
  const Vec3& n = m_scene->polygons[polygon].normal;
  auto nearest = [](const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double l2 = dot(ab, ab);
    return a + ab * (l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0);
  };
  // Inside a counter-clockwise ring: left of every edge
  auto inside = [&](const std::vector<Vec3>& ring, const Vec3& p) {
    for (size_t k = 0; k < ring.size(); ++k) {
      const Vec3 ab = ring[(k + 1) % ring.size()] - ring[k];
      if (!(dot(cross(ab, p - ring[k]), n) > tol::kMeshCollinear * dot(ab, ab))) return false;
    }
    return true;
  };
  auto onOutline = [&](const Vec3& p) {
    for (const std::vector<Vec3>& ring : it->second.outlines)
      for (size_t k = 0; k < ring.size(); ++k) {
        const Vec3& a = ring[k];
        const Vec3& b = ring[(k + 1) % ring.size()];
        if (length(p - nearest(p, a, b)) <= tol::kMeshCollinear * length(b - a)) return true;
      }
    return false;
  };
  if (!onOutline(x)) return x;
  Vec3 best = x;
  double bestD = it->second.offset;
  const std::vector<Vec3>& r = it->second.replaced;
  for (size_t k = 0; k + 1 < r.size(); k += 2) {
    const Vec3 p = nearest(x, r[k], r[k + 1]);
    const double d = length(p - x);
    // the nearest edge off the outline (a replaced contact edge lies along it)
    if (d > bestD || onOutline(p)) continue;
    bool hidden = false;
    for (const std::vector<Vec3>& ring : it->second.outlines) hidden = hidden || inside(ring, p);
    if (!hidden) best = p, bestD = d;
  }
  return best;
}

int Mesh::subdivide(int e) {
  if (m_elements[e].childCount > 0) return m_elements[e].firstChild;
  PENUMBRA_CHECK(m_elements[e].shape != ElementShape::Cluster, "a cluster without children cannot be split");
  const Element parent = m_elements[e];
  return attachChildren(e, regularChildren(parent));
}

std::vector<Vec3> Mesh::cornerPositions(int e) const {
  const Element& el = m_elements[e];
  std::vector<Vec3> out;
  if (el.shape == ElementShape::Polygon && el.cornerCount == 0) return m_scene->polygons[el.polygon].vertices;
  if (el.shape == ElementShape::Cluster) {
    if (auto it = m_outlines.find(e); it != m_outlines.end())
      for (int v : it->second) out.push_back(m_vertices[v]);
    return out;
  }
  for (int k = 0; k < el.cornerCount; ++k) out.push_back(m_vertices[el.corners[k]]);
  return out;
}

Vec3 Mesh::samplePoint(int e, double u, double v) const {
  const Element& el = m_elements[e];
  switch (el.shape) {
    case ElementShape::Quad: {
      const Vec3 &a = m_vertices[el.corners[0]], &b = m_vertices[el.corners[1]], &c = m_vertices[el.corners[2]],
                 &d = m_vertices[el.corners[3]];
      return a * ((1 - u) * (1 - v)) + b * (u * (1 - v)) + c * (u * v) + d * ((1 - u) * v);
    }
    case ElementShape::Triangle: {
      const double su = std::sqrt(u);
      return m_vertices[el.corners[0]] * (1 - su) + m_vertices[el.corners[1]] * (su * (1 - v)) +
             m_vertices[el.corners[2]] * (su * v);
    }
    case ElementShape::Polygon:
    case ElementShape::Cluster: {
      if (el.childCount == 0) {
        // Unsplit polygon: pick a fan triangle from vertex 0 by area, then sample it.
        const std::vector<Vec3>& p = m_scene->polygons[el.polygon].vertices;
        double target = u * el.area, acc = 0;
        for (size_t k = 1; k + 1 < p.size(); ++k) {
          double a = 0.5 * length(cross(p[k] - p[0], p[k + 1] - p[0]));
          if (acc + a >= target || k + 2 == p.size()) {
            double uu = a > 0 ? std::clamp((target - acc) / a, 0.0, 1.0 - tol::kBelowOne) : 0.5;
            double su = std::sqrt(uu);
            return p[0] * (1 - su) + p[k] * (su * (1 - v)) + p[k + 1] * (su * v);
          }
          acc += a;
        }
        return el.centroid;
      }
      double target = u * el.area, acc = 0;
      for (int k = 0; k < el.childCount; ++k) {
        const Element& c = m_elements[el.firstChild + k];
        if (acc + c.area >= target || k + 1 == el.childCount) {
          double uu = c.area > 0 ? std::clamp((target - acc) / c.area, 0.0, 1.0 - tol::kBelowOne) : 0.5;
          return samplePoint(el.firstChild + k, uu, v);
        }
        acc += c.area;
      }
      return el.centroid;
    }
  }
  return el.centroid;
}

int Mesh::locateLeaf(int polygon, const Vec3& p) const {
  const AxisFrame frame = AxisFrame::oriented(m_scene->polygons[polygon].normal);
  const auto q = frame(p);
  // How far q lies outside the convex polygon of vertex ids `ids` (<= 0 inside), in plane units.
  auto outsideOf = [&](auto begin, size_t n) {
    double worst = -INFINITY;
    for (size_t k = 0; k < n; ++k) {
      auto a = frame(m_vertices[begin[k]]);
      auto b = frame(m_vertices[begin[(k + 1) % n]]);
      double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      worst = std::max(worst, -cross2(a, b, q) / (len > 0 ? len : 1));
    }
    return worst;
  };
  // A lower bound of the distance outside e: exact for elements with corners, the outline for clusters,
  // none (−∞) for an unsplit polygon root.
  auto bound = [&](int e) -> double {
    const Element& el = m_elements[e];
    if (el.cornerCount > 0) return outsideOf(el.corners.begin(), el.cornerCount);
    if (auto it = m_outlines.find(e); it != m_outlines.end() && it->second.size() >= 3)
      return outsideOf(it->second.begin(), it->second.size());
    return -INFINITY;
  };
  // Depth-first, pruned by the bounds: the first leaf containing q, else the leaf q is least outside of.
  int best = m_roots[polygon];
  double bestOut = INFINITY;
  auto search = [&](auto&& self, int e) -> bool {
    const double b = bound(e);
    if (b >= bestOut) return false;
    const Element& el = m_elements[e];
    if (el.isLeaf()) {
      const double o = el.cornerCount > 0 ? b : 0;
      if (o < bestOut) {
        bestOut = o;
        best = e;
      }
      return o <= 0;
    }
    // Children nearest first (most are far outside and pruned at once).
    std::array<std::pair<double, int>, 8> small;
    std::vector<std::pair<double, int>> large;
    std::pair<double, int>* order = small.data();
    if (el.childCount > static_cast<int>(small.size())) {
      large.resize(el.childCount);
      order = large.data();
    }
    for (int k = 0; k < el.childCount; ++k) order[k] = {bound(el.firstChild + k), el.firstChild + k};
    std::sort(order, order + el.childCount);
    for (int k = 0; k < el.childCount; ++k) {
      if (order[k].first >= bestOut) break;
      if (self(self, order[k].second)) return true;
    }
    return false;
  };
  search(search, m_roots[polygon]);
  return best;
}

int Mesh::cornerWeights(int e, const Vec3& p, std::array<double, 4>& w) const {
  const Element& el = m_elements[e];
  w = {0, 0, 0, 0};
  if (el.cornerCount == 0) return 0;
  const AxisFrame frame = AxisFrame::oriented(m_scene->polygons[el.polygon].normal);
  const auto q = frame(p);
  if (el.cornerCount == 3) {
    auto a = frame(m_vertices[el.corners[0]]), b = frame(m_vertices[el.corners[1]]),
         c = frame(m_vertices[el.corners[2]]);
    double area = cross2(a, b, c);
    if (area == 0) {
      w = {1.0 / 3, 1.0 / 3, 1.0 / 3, 0};
      return 3;
    }
    w[0] = cross2(b, c, q) / area;
    w[1] = cross2(c, a, q) / area;
    w[2] = 1 - w[0] - w[1];
    return 3;
  }
  // Inverse bilinear map by Newton's method from the centre (converges for convex quads).
  std::array<Vec2, 4> c;
  for (int k = 0; k < 4; ++k) c[k] = frame(m_vertices[el.corners[k]]);
  double s = 0.5, t = 0.5;
  for (int it = 0; it < 12; ++it) {
    double x = (1 - s) * (1 - t) * c[0][0] + s * (1 - t) * c[1][0] + s * t * c[2][0] + (1 - s) * t * c[3][0] - q[0];
    double y = (1 - s) * (1 - t) * c[0][1] + s * (1 - t) * c[1][1] + s * t * c[2][1] + (1 - s) * t * c[3][1] - q[1];
    double xs = (1 - t) * (c[1][0] - c[0][0]) + t * (c[2][0] - c[3][0]);
    double ys = (1 - t) * (c[1][1] - c[0][1]) + t * (c[2][1] - c[3][1]);
    double xt = (1 - s) * (c[3][0] - c[0][0]) + s * (c[2][0] - c[1][0]);
    double yt = (1 - s) * (c[3][1] - c[0][1]) + s * (c[2][1] - c[1][1]);
    double det = xs * yt - xt * ys;
    if (det == 0) break;
    double ds = (x * yt - xt * y) / det, dt = (xs * y - x * ys) / det;
    s -= ds;
    t -= dt;
    if (std::fabs(ds) + std::fabs(dt) < tol::kNewtonStep) break;
  }
  s = std::clamp(s, 0.0, 1.0);
  t = std::clamp(t, 0.0, 1.0);
  w = {(1 - s) * (1 - t), s * (1 - t), s * t, (1 - s) * t};
  return 4;
}

std::vector<EdgeMatch> Mesh::matchLeafEdges() const {
  // Per polygon: the leaves' directed edges in the polygon's 2D frame, bucketed in a uniform grid over
  // their bounding boxes; candidate pairs in a shared cell are tested for collinear opposite overlap.
  std::vector<std::vector<int>> leavesOf(m_roots.size());
  for (int e = 0; e < elementCount(); ++e)
    if (m_elements[e].isLeaf() && m_elements[e].cornerCount >= 3) leavesOf[m_elements[e].polygon].push_back(e);
  std::vector<EdgeMatch> out;
  struct Edge {
    Vec2 a, b;
    int leaf, k;
  };
  for (size_t poly = 0; poly < leavesOf.size(); ++poly) {
    const std::vector<int>& ls = leavesOf[poly];
    if (ls.size() < 2) continue;
    const AxisFrame frame = AxisFrame::oriented(m_scene->polygons[poly].normal);
    std::vector<Edge> edges;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int e : ls) {
      const Element& el = m_elements[e];
      for (int k = 0; k < el.cornerCount; ++k) {
        Edge ed{frame(m_vertices[el.corners[k]]), frame(m_vertices[el.corners[(k + 1) % el.cornerCount]]), e, k};
        for (int d = 0; d < 2; ++d) {
          lo[d] = std::min({lo[d], ed.a[d], ed.b[d]});
          hi[d] = std::max({hi[d], ed.a[d], ed.b[d]});
        }
        edges.push_back(ed);
      }
    }
    const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    const double slack = tol::kMeshCollinear * extent;
    // Grid of about one cell per leaf.
    const int side = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(ls.size()))), 1, 1024);
    const double cw = std::max((hi[0] - lo[0]) / side, slack), ch = std::max((hi[1] - lo[1]) / side, slack);
    std::vector<std::vector<int>> grid(static_cast<size_t>(side) * side);
    auto cellRange = [&](const Edge& ed, int& x0, int& x1, int& y0, int& y1) {
      x0 = std::clamp(static_cast<int>((std::min(ed.a[0], ed.b[0]) - slack - lo[0]) / cw), 0, side - 1);
      x1 = std::clamp(static_cast<int>((std::max(ed.a[0], ed.b[0]) + slack - lo[0]) / cw), 0, side - 1);
      y0 = std::clamp(static_cast<int>((std::min(ed.a[1], ed.b[1]) - slack - lo[1]) / ch), 0, side - 1);
      y1 = std::clamp(static_cast<int>((std::max(ed.a[1], ed.b[1]) + slack - lo[1]) / ch), 0, side - 1);
    };
    for (size_t i = 0; i < edges.size(); ++i) {
      int x0, x1, y0, y1;
      cellRange(edges[i], x0, x1, y0, y1);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) grid[static_cast<size_t>(y) * side + x].push_back(static_cast<int>(i));
    }
    // Distance of q from the line of e (signed), and the parameter of q along e in length units.
    auto offLine = [](const Edge& e, const Vec2& q, double len) {
      return ((e.b[0] - e.a[0]) * (q[1] - e.a[1]) - (e.b[1] - e.a[1]) * (q[0] - e.a[0])) / len;
    };
    auto along = [](const Edge& e, const Vec2& q, double len) {
      return ((e.b[0] - e.a[0]) * (q[0] - e.a[0]) + (e.b[1] - e.a[1]) * (q[1] - e.a[1])) / len;
    };
    std::vector<int> seen;
    for (size_t i = 0; i < edges.size(); ++i) {
      const Edge& e = edges[i];
      const double len = std::hypot(e.b[0] - e.a[0], e.b[1] - e.a[1]);
      if (len <= slack) continue;
      int x0, x1, y0, y1;
      cellRange(e, x0, x1, y0, y1);
      seen.clear();
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
          for (int j : grid[static_cast<size_t>(y) * side + x])
            if (static_cast<size_t>(j) > i) seen.push_back(j);
      std::sort(seen.begin(), seen.end());
      seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
      for (int j : seen) {
        const Edge& f = edges[j];
        if (f.leaf == e.leaf) continue;
        const double flen = std::hypot(f.b[0] - f.a[0], f.b[1] - f.a[1]);
        if (flen <= slack) continue;
        if ((e.b[0] - e.a[0]) * (f.b[0] - f.a[0]) + (e.b[1] - e.a[1]) * (f.b[1] - f.a[1]) >= 0) continue;
        if (std::fabs(offLine(e, f.a, len)) > slack || std::fabs(offLine(e, f.b, len)) > slack) continue;
        if (std::fabs(offLine(f, e.a, flen)) > slack || std::fabs(offLine(f, e.b, flen)) > slack) continue;
        const double s0 = along(e, f.a, len), s1 = along(e, f.b, len);
        const double overlap = std::min(len, std::max(s0, s1)) - std::max(0.0, std::min(s0, s1));
        if (overlap <= slack) continue;
        out.push_back({e.leaf, e.k, f.leaf, f.k});
      }
    }
  }
  return out;
}

std::vector<std::vector<int>> Mesh::leafNeighbours() const {
  std::vector<std::vector<int>> out(elementCount());
  for (const EdgeMatch& m : matchLeafEdges()) {
    out[m.leafA].push_back(m.leafB);
    out[m.leafB].push_back(m.leafA);
  }
  for (auto& n : out) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return out;
}

const LeafBoundaries& Mesh::leafBoundaries() const {
  // Fast path without the lock (every pixel sample asks): the mesh is not split while it is read.
  if (m_boundaryCache.elementCount.load(std::memory_order_acquire) == elementCount()) return m_boundaryCache.boundaries;
  std::lock_guard<std::mutex> lock(m_boundaryCache.mutex);
  if (m_boundaryCache.elementCount.load(std::memory_order_relaxed) == elementCount()) return m_boundaryCache.boundaries;
  // T-vertices: the end points of a matched edge lying strictly inside the other edge.
  const int n = elementCount();
  std::vector<std::vector<std::pair<double, int>>> inside;  // per (leaf, edge) slot: (parameter, vertex)
  std::vector<int> slot(n + 1, 0);
  for (int e = 0; e < n; ++e) slot[e + 1] = slot[e] + (m_elements[e].isLeaf() ? m_elements[e].cornerCount : 0);
  inside.resize(slot[n]);
  auto addInside = [&](int leaf, int k, int v) {
    const Element& el = m_elements[leaf];
    const int a = el.corners[k], b = el.corners[(k + 1) % el.cornerCount];
    if (v == a || v == b) return;
    const Vec3 d = m_vertices[b] - m_vertices[a];
    const double len2 = dot(d, d);
    const double t = dot(m_vertices[v] - m_vertices[a], d) / len2;
    // Strictly inside, by more than the matching tolerance's order (a shared end point is not a T-vertex).
    if (t <= tol::kTVertexInterior || t >= 1 - tol::kTVertexInterior) return;
    inside[slot[leaf] + k].emplace_back(t, v);
  };
  for (const EdgeMatch& m : matchLeafEdges()) {
    const Element& A = m_elements[m.leafA];
    const Element& B = m_elements[m.leafB];
    addInside(m.leafA, m.edgeA, B.corners[m.edgeB]);
    addInside(m.leafA, m.edgeA, B.corners[(m.edgeB + 1) % B.cornerCount]);
    addInside(m.leafB, m.edgeB, A.corners[m.edgeA]);
    addInside(m.leafB, m.edgeB, A.corners[(m.edgeA + 1) % A.cornerCount]);
  }
  LeafBoundaries& lb = m_boundaryCache.boundaries;
  lb.offsets.assign(n + 1, 0);
  lb.vertices.clear();
  for (int e = 0; e < n; ++e) {
    const Element& el = m_elements[e];
    if (el.isLeaf())
      for (int k = 0; k < el.cornerCount; ++k) {
        lb.vertices.push_back(el.corners[k]);
        auto& in = inside[slot[e] + k];
        std::sort(in.begin(), in.end());
        for (size_t i = 0; i < in.size(); ++i)
          if (i == 0 || in[i].second != in[i - 1].second) lb.vertices.push_back(in[i].second);
      }
    lb.offsets[e + 1] = static_cast<int>(lb.vertices.size());
  }
  m_boundaryCache.elementCount.store(n, std::memory_order_release);
  return lb;
}

std::span<const int> Mesh::boundaryWeights(int e, const Vec3& p, std::vector<double>& w) const {
  const Element& el = m_elements[e];
  const std::span<const int> ring = leafBoundaries().of(e);
  w.assign(ring.size(), 0.0);
  if (ring.empty()) return ring;
  if (static_cast<int>(ring.size()) == el.cornerCount) {
    std::array<double, 4> cw;
    cornerWeights(e, p, cw);
    for (int k = 0; k < el.cornerCount; ++k) w[k] = cw[k];
    return ring;
  }
  // Mean value coordinates (Floater 2003) in the polygon's 2D frame; on an edge piece (or a vertex),
  // linear interpolation along it.
  const AxisFrame frame = AxisFrame::oriented(m_scene->polygons[el.polygon].normal);
  const auto q = frame(p);
  const size_t m = ring.size();
  std::vector<Vec2> s(m);
  std::vector<double> r(m);
  double scale = 0;
  for (size_t i = 0; i < m; ++i) {
    const auto v = frame(m_vertices[ring[i]]);
    s[i] = {v[0] - q[0], v[1] - q[1]};
    r[i] = std::hypot(s[i][0], s[i][1]);
    scale = std::max(scale, r[i]);
  }
  const double eps = tol::kInterpolationCoincide * scale;
  for (size_t i = 0; i < m; ++i) {
    if (r[i] <= eps) {
      w[i] = 1;
      return ring;
    }
    const size_t j = (i + 1) % m;
    const double cr = s[i][0] * s[j][1] - s[i][1] * s[j][0];
    const double dt = s[i][0] * s[j][0] + s[i][1] * s[j][1];
    const double len = std::hypot(s[j][0] - s[i][0], s[j][1] - s[i][1]);
    if (std::fabs(cr) <= eps * len && dt < 0) {  // on the piece from i to j
      const double t = r[i] / (r[i] + r[j]);
      w[i] = 1 - t;
      w[j] = t;
      return ring;
    }
  }
  // tan(α_i / 2) = (r_i r_j − s_i·s_j) / (s_i × s_j) for the angle α_i between s_i and s_{i+1}.
  std::vector<double> tanHalf(m);
  for (size_t i = 0; i < m; ++i) {
    const size_t j = (i + 1) % m;
    const double cr = s[i][0] * s[j][1] - s[i][1] * s[j][0];
    const double dt = s[i][0] * s[j][0] + s[i][1] * s[j][1];
    tanHalf[i] = (r[i] * r[j] - dt) / cr;
  }
  double sum = 0;
  for (size_t i = 0; i < m; ++i) {
    w[i] = (tanHalf[(i + m - 1) % m] + tanHalf[i]) / r[i];
    sum += w[i];
  }
  for (double& x : w) x /= sum;
  return ring;
}

std::vector<int> Mesh::leaves() const {
  std::vector<int> out;
  for (int e = 0; e < elementCount(); ++e)
    if (m_elements[e].isLeaf()) out.push_back(e);
  return out;
}

int Mesh::leafCount() const {
  int n = 0;
  for (const Element& e : m_elements) n += e.isLeaf() ? 1 : 0;
  return n;
}

void Mesh::validate() const {
  for (int e = 0; e < elementCount(); ++e) {
    const Element& el = m_elements[e];
    if (el.childCount == 0) continue;
    double sum = 0;
    for (const Element& c : childElements(e)) {
      PENUMBRA_CHECK(c.parent == e, "child does not name its parent");
      PENUMBRA_CHECK(c.depth == el.depth + 1, "child depth is not parent depth + 1");
      PENUMBRA_CHECK(c.polygon == el.polygon, "child belongs to another polygon");
      sum += c.area;
    }
    PENUMBRA_CHECK(std::fabs(sum - el.area) <= tol::kAreaSum * el.area, "children areas do not sum to the parent's");
  }
}

}  // namespace penumbra
