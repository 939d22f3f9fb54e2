#include "hierarchy/mesh.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "geometry/form_factor.h"
#include "geometry/polygon.h"

namespace penumbra {
namespace {

/// 2D coordinates of p in the plane with normal n, dropping n's dominant axis (orientation kept).
struct PlaneFrame {
  int ax, ay;
  double sign;
  explicit PlaneFrame(const Vec3& n) {
    int drop = dominantAxis(n);
    ax = (drop + 1) % 3;
    ay = (drop + 2) % 3;
    sign = n[drop] >= 0 ? 1.0 : -1.0;
  }
  std::array<double, 2> operator()(const Vec3& p) const { return {p[ax], sign * p[ay]}; }
};

double cross2(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace

Mesh Mesh::fromScene(const Scene& scene, double minArea) {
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
    if (e.shape == ElementShape::Polygon) mesh.subdivide(mesh.m_roots.back());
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

int Mesh::subdivide(int e) {
  if (m_elements[e].childCount > 0) return m_elements[e].firstChild;
  PENUMBRA_CHECK(m_elements[e].shape != ElementShape::Cluster, "a cluster without children cannot be split");
  const Element parent = m_elements[e];
  std::vector<Element> kids;
  auto child = [&](std::initializer_list<int> corners) {
    Element c;
    c.polygon = parent.polygon;
    c.parent = e;
    c.depth = parent.depth + 1;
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
    const Polygon& poly = m_scene->polygons[parent.polygon];
    const int n = static_cast<int>(poly.vertices.size());
    std::vector<int> ring(n);
    for (int k = 0; k < n; ++k) ring[k] = addVertex(poly.vertices[k]);
    int centre = addVertex(parent.centroid);
    for (int k = 0; k < n; ++k) child({centre, ring[k], ring[(k + 1) % n]});
  }
  const int first = static_cast<int>(m_elements.size());
  for (const Element& k : kids) m_elements.push_back(k);
  m_elements[e].firstChild = first;
  m_elements[e].childCount = static_cast<int>(kids.size());
  return first;
}

std::vector<Vec3> Mesh::cornerPositions(int e) const {
  const Element& el = m_elements[e];
  std::vector<Vec3> out;
  if (el.shape == ElementShape::Polygon && el.cornerCount == 0) return m_scene->polygons[el.polygon].vertices;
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
            double uu = a > 0 ? std::clamp((target - acc) / a, 0.0, 1.0 - 1e-16) : 0.5;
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
          double uu = c.area > 0 ? std::clamp((target - acc) / c.area, 0.0, 1.0 - 1e-16) : 0.5;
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
  const PlaneFrame frame(m_scene->polygons[polygon].normal);
  const auto q = frame(p);
  // How far p lies outside element e (<= 0 inside), in 2D plane units × edge length.
  auto outside = [&](auto&& self, int e) -> double {
    const Element& el = m_elements[e];
    if (el.cornerCount == 0) {
      if (el.childCount == 0) return 0;  // unsplit polygon root: the point is on the polygon
      double best = INFINITY;
      for (int k = 0; k < el.childCount; ++k) best = std::min(best, self(self, el.firstChild + k));
      return best;
    }
    double worst = -INFINITY;
    for (int k = 0; k < el.cornerCount; ++k) {
      auto a = frame(m_vertices[el.corners[k]]);
      auto b = frame(m_vertices[el.corners[(k + 1) % el.cornerCount]]);
      double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      worst = std::max(worst, -cross2(a, b, q) / (len > 0 ? len : 1));
    }
    return worst;
  };
  int e = m_roots[polygon];
  while (m_elements[e].childCount > 0) {
    const Element& el = m_elements[e];
    int best = el.firstChild;
    double bestOut = INFINITY;
    for (int k = 0; k < el.childCount; ++k) {
      double o = outside(outside, el.firstChild + k);
      if (o < bestOut) {
        bestOut = o;
        best = el.firstChild + k;
      }
      if (o <= 0) break;
    }
    e = best;
  }
  return e;
}

int Mesh::cornerWeights(int e, const Vec3& p, std::array<double, 4>& w) const {
  const Element& el = m_elements[e];
  w = {0, 0, 0, 0};
  if (el.cornerCount == 0) return 0;
  const PlaneFrame frame(m_scene->polygons[el.polygon].normal);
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
  std::array<std::array<double, 2>, 4> c;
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
    if (std::fabs(ds) + std::fabs(dt) < 1e-14) break;
  }
  s = std::clamp(s, 0.0, 1.0);
  t = std::clamp(t, 0.0, 1.0);
  w = {(1 - s) * (1 - t), s * (1 - t), s * t, (1 - s) * t};
  return 4;
}

std::vector<std::vector<int>> Mesh::leafNeighbours() const {
  auto key = [](int a, int b) { return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b); };
  // Directed leaf edges, and the edge each midpoint vertex splits.
  std::unordered_map<uint64_t, int> edgeOwner;
  for (int e = 0; e < elementCount(); ++e) {
    const Element& el = m_elements[e];
    if (!el.isLeaf()) continue;
    for (int k = 0; k < el.cornerCount; ++k) edgeOwner[key(el.corners[k], el.corners[(k + 1) % el.cornerCount])] = e;
  }
  std::unordered_map<int, std::pair<int, int>> splitEdge;
  for (const auto& [k, m] : m_midpoints) splitEdge[m] = {static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu)};

  std::vector<std::vector<int>> out(elementCount());
  // Finer or equal neighbours across directed edge a→b: the reverse edge, or the reverses of its halves.
  auto down = [&](auto&& self, int a, int b, std::vector<int>& found) -> bool {
    auto it = edgeOwner.find(key(b, a));
    if (it != edgeOwner.end()) {
      found.push_back(it->second);
      return true;
    }
    const int m = findMidpoint(a, b);
    if (m < 0) return false;
    const bool l = self(self, a, m, found);
    const bool r = self(self, m, b, found);
    return l || r;
  };
  // Coarser neighbour: the directed edge u→w that a→b is half of, climbing until one owns its reverse.
  auto up = [&](auto&& self, int a, int b, std::vector<int>& found) -> void {
    int u = -1, w = -1;
    if (auto it = splitEdge.find(a); it != splitEdge.end()) {
      const auto [x, y] = it->second;
      if (b == y) u = x, w = y;
      else if (b == x) u = y, w = x;
    }
    if (u < 0)
      if (auto it = splitEdge.find(b); it != splitEdge.end()) {
        const auto [x, y] = it->second;
        if (a == x) u = x, w = y;
        else if (a == y) u = y, w = x;
      }
    if (u < 0) return;
    auto owner = edgeOwner.find(key(w, u));
    if (owner != edgeOwner.end()) {
      found.push_back(owner->second);
      return;
    }
    self(self, u, w, found);
  };
  for (int e = 0; e < elementCount(); ++e) {
    const Element& el = m_elements[e];
    if (!el.isLeaf()) continue;
    std::vector<int>& found = out[e];
    for (int k = 0; k < el.cornerCount; ++k) {
      const int a = el.corners[k], b = el.corners[(k + 1) % el.cornerCount];
      if (!down(down, a, b, found)) up(up, a, b, found);
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
  }
  return out;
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
    PENUMBRA_CHECK(std::fabs(sum - el.area) <= 1e-9 * el.area, "children areas do not sum to the parent's");
  }
}

}  // namespace penumbra
