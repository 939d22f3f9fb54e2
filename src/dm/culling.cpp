#include "dm/culling.h"

#include "dm/events_internal.h"
#include "geometry/tolerances.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace penumbra::dm {

namespace {

constexpr int kLeafSize = 4;

/// The range of plane-like linear function g·(x − a) over a box: centre value ± radius.
void linearRange(const Bounds3& b, const Vec3& g, const Vec3& a, double& lo, double& hi) {
  const Vec3 c = b.center(), h = (b.hi - b.lo) * 0.5;
  const double mid = dot(g, c - a);
  const double r = std::fabs(g.x) * h.x + std::fabs(g.y) * h.y + std::fabs(g.z) * h.z;
  lo = mid - r;
  hi = mid + r;
}

}  // namespace

BoxTree::BoxTree(const std::vector<Bounds3>& boxes) : m_boxes(boxes), m_count(boxes.size()) {
  std::vector<int> items;
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i)
    if (!boxes[i].empty()) items.push_back(i);
  if (items.empty()) return;
  m_nodes.reserve(2 * items.size() / kLeafSize + 2);
  build(items, 0, static_cast<int>(items.size()), boxes);
  m_items = std::move(items);
}

int BoxTree::build(std::vector<int>& items, int first, int count, const std::vector<Bounds3>& boxes) {
  const int id = static_cast<int>(m_nodes.size());
  m_nodes.emplace_back();
  Bounds3 box, centres;
  for (int i = first; i < first + count; ++i) {
    box.extend(boxes[items[i]]);
    centres.extend(boxes[items[i]].center());
  }
  m_nodes[id].box = box;
  if (count <= kLeafSize) {
    m_nodes[id].first = first;
    m_nodes[id].count = count;
    return id;
  }
  // Median split of the centres along their longest axis (ties by index: deterministic)
  const Vec3 ext = centres.diagonal();
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const int half = count / 2;
  std::nth_element(items.begin() + first, items.begin() + first + half, items.begin() + first + count, [&](int p, int q) {
    const double cp = boxes[p].center()[axis], cq = boxes[q].center()[axis];
    return cp < cq || (cp == cq && p < q);
  });
  const int left = build(items, first, half, boxes);
  const int right = build(items, first + half, count - half, boxes);
  m_nodes[id].left = left;
  m_nodes[id].right = right;
  return id;
}

BoxTree BoxTree::everything(size_t n) {
  BoxTree t;
  t.m_count = n;
  t.m_everything = true;
  return t;
}

template <class Accept>
void BoxTree::collect(const Accept& accept, std::vector<int>& out) const {
  out.clear();
  if (m_everything) {
    for (int i = 0; i < static_cast<int>(m_count); ++i) out.push_back(i);
    return;
  }
  if (m_nodes.empty()) return;
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = m_nodes[stack[--top]];
    if (!accept(n.box)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i)
        if (accept(m_boxes[m_items[i]])) out.push_back(m_items[i]);
      continue;
    }
    stack[top++] = n.left;
    stack[top++] = n.right;
  }
  std::sort(out.begin(), out.end());
}

void BoxTree::nearPlane(const Plane& plane, double pad, std::vector<int>& out) const {
  collect(
      [&](const Bounds3& b) {
        double lo, hi;
        linearRange(b, plane.n, Vec3{}, lo, hi);
        return lo - plane.d <= pad && hi - plane.d >= -pad;
      },
      out);
}

void BoxTree::alongLine(const Vec3& o, const Vec3& w, double tmin, double tmax, double pad, std::vector<int>& out) const {
  collect(
      [&](const Bounds3& b) {
        // Slabs: the parameter interval where the line is inside each grown slab
        double t0 = tmin, t1 = tmax;
        for (int k = 0; k < 3; ++k) {
          const double lo = b.lo[k] - pad, hi = b.hi[k] + pad;
          if (w[k] == 0) {
            if (o[k] < lo || o[k] > hi) return false;
            continue;
          }
          double ta = (lo - o[k]) / w[k], tb = (hi - o[k]) / w[k];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          if (t0 > t1) return false;
        }
        return true;
      },
      out);
}

void BoxTree::overlapping(const Bounds3& box, double pad, std::vector<int>& out) const {
  collect(
      [&](const Bounds3& b) {
        for (int k = 0; k < 3; ++k)
          if (b.lo[k] > box.hi[k] + pad || b.hi[k] < box.lo[k] - pad) return false;
        return true;
      },
      out);
}

void BoxTree::inLineWedge(const Vec3& a, const Vec3& d, const std::vector<Vec3>& light, double tolerance,
                          double slack, std::vector<int>& out) const {
  // g_k·(x − a) = (d × (x − a))·(L_k − a) is the unnormalised side of L_k of the plane through the line
  // and x, whose normal has length |d × (x − a)| ≤ |d| |x − a|
  std::vector<Vec3> g;
  for (const Vec3& l : light) g.push_back(cross(l - a, d));
  const double dl = length(d);
  collect(
      [&](const Bounds3& b) {
        const double reach = length(b.center() - a) + 0.5 * length(b.diagonal());
        const double t = dl * (tolerance * reach + slack);
        bool allAbove = true, allBelow = true;
        for (const Vec3& gk : g) {
          double lo, hi;
          linearRange(b, gk, a, lo, hi);
          allAbove = allAbove && lo > t;
          allBelow = allBelow && hi < -t;
          if (!allAbove && !allBelow) return true;
        }
        return false;
      },
      out);
}

Bounds3 polygonBox(const std::vector<Vec3>& v) {
  Bounds3 box;
  for (const Vec3& p : v) box.extend(p);
  return box;
}

/// A box standing for "everywhere" (finite, so that its centre and the tree's median split stay numbers)
constexpr double kUnbounded = 1e30;

Bounds3 grownPolygonBox(const std::vector<Vec3>& v, const Plane& plane, double margin) {
  Bounds3 box;
  std::vector<int> kept;  // edges of positive length (insideMargin skips the others)
  std::vector<Vec3> m;
  // Outward normals e × n for a counter-clockwise polygon; flipped for a clockwise one
  Vec3 areaVector{};
  for (size_t i = 0; i < v.size(); ++i) areaVector += cross(v[i], v[(i + 1) % v.size()]);
  const double orient = dot(areaVector, plane.n) < 0 ? -1 : 1;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec3 e = v[(i + 1) % v.size()] - v[i];
    const double l = length(e);
    if (l == 0) continue;
    kept.push_back(static_cast<int>(i));
    m.push_back(cross(e, plane.n) * (orient / l));
  }
  if (kept.size() < 3) {
    box.lo = Vec3{-kUnbounded, -kUnbounded, -kUnbounded};
    box.hi = Vec3{kUnbounded, kUnbounded, kUnbounded};
    return box;
  }
  for (size_t k = 0; k < kept.size(); ++k) {
    const Vec3& m1 = m[(k + kept.size() - 1) % kept.size()];
    const Vec3& m2 = m[k];
    const double den = 1 + dot(m1, m2);
    if (!(den > tol::kDmCullSpike)) {
      box.lo = Vec3{-kUnbounded, -kUnbounded, -kUnbounded};
      box.hi = Vec3{kUnbounded, kUnbounded, kUnbounded};
      return box;
    }
    const Vec3 p = v[kept[k]];
    box.extend(p);
    box.extend(p + (m1 + m2) * (margin / den));
  }
  // Off-plane vertices (the polygon's own planarity) and the normal's length
  double off = 0;
  for (const Vec3& p : v) off = std::max(off, std::fabs(plane.value(p)));
  const double grow = off + margin;
  box.lo = box.lo - Vec3{grow, grow, grow};
  box.hi = box.hi + Vec3{grow, grow, grow};
  return box;
}

void LightContext::buildCulling() {
  cullPad = tol::kDmCullMargin * scale;
  std::vector<Bounds3> boxes(occluders.size()), hit(occluders.size());
  for (size_t o = 0; o < occluders.size(); ++o) {
    for (const Vec3& p : occluders[o].vertices) boxes[o].extend(p);
    hit[o] = grownPolygonBox(occluders[o].vertices, occluders[o].plane, eeeTouch);
  }
  occluderTree = BoxTree(boxes);
  occluderHitTree = BoxTree(hit);
  boxes.assign(receivers.size(), {});
  for (size_t r = 0; r < receivers.size(); ++r)
    for (const Vec3& p : receivers[r].front) boxes[r].extend(p);
  receiverTree = BoxTree(boxes);
  boxes.assign(edges.size(), {});
  for (size_t e = 0; e < edges.size(); ++e) {
    boxes[e].extend(vertices[edges[e].a]);
    boxes[e].extend(vertices[edges[e].b]);
  }
  edgeTree = BoxTree(boxes);
  boxes.assign(vertices.size(), {});
  for (size_t v = 0; v < vertices.size(); ++v) boxes[v].extend(vertices[v]);
  vertexTree = BoxTree(boxes);
}

void LightContext::disableCulling() {
  occluderTree = BoxTree::everything(occluders.size());
  occluderHitTree = BoxTree::everything(occluders.size());
  receiverTree = BoxTree::everything(receivers.size());
  edgeTree = BoxTree::everything(edges.size());
  vertexTree = BoxTree::everything(vertices.size());
}

}  // namespace penumbra::dm
