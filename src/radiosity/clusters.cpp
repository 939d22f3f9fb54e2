#include "radiosity/clusters.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/error.h"
#include "core/rng.h"

namespace penumbra {
namespace {

double axisOf(const Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

/// The largest (±ω_k)⁺ over the directions ω within `spread` of unit w, in axisArea's order.
std::array<double, 6> axisReach(const Vec3& w, double spread) {
  std::array<double, 6> out{};
  for (int k = 0; k < 3; ++k) {
    const double c = axisOf(w, k);
    for (int s = 0; s < 2; ++s) {
      const double angle = std::acos(std::clamp(s == 0 ? c : -c, -1.0, 1.0)) - spread;
      out[2 * k + s] = angle <= 0 ? 1.0 : (angle >= 0.5 * std::numbers::pi ? 0.0 : std::cos(angle));
    }
  }
  return out;
}

double dot6(const std::array<double, 6>& a, const std::array<double, 6>& b) {
  double s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

ClusterTree::ClusterTree(const Scene& scene) {
  const int n = static_cast<int>(scene.polygons.size());
  PENUMBRA_CHECK(n > 0, "a cluster tree needs polygons");
  std::vector<Vec3> centroids(n);
  m_order.resize(n);
  for (int i = 0; i < n; ++i) {
    Vec3 c;
    for (const Vec3& v : scene.polygons[i].vertices) c += v;
    centroids[i] = c / static_cast<double>(scene.polygons[i].vertices.size());
    m_order[i] = i;
  }
  m_nodes.reserve(2 * n);
  build(scene, centroids, 0, n);
  m_areaPrefix.assign(n + 1, 0);
  m_emitPrefix.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Polygon& p = scene.polygons[m_order[i]];
    m_areaPrefix[i + 1] = m_areaPrefix[i] + p.area;
    m_emitPrefix[i + 1] = m_emitPrefix[i] + scene.materials[p.material].emission.maxComponent() * p.area;
  }
  buildCones(scene);
  m_leafOf.assign(n, -1);
  for (int k = 0; k < nodeCount(); ++k)
    if (m_nodes[k].isLeaf()) m_leafOf[polygonOf(k)] = k;
}

int ClusterTree::build(const Scene& scene, std::vector<Vec3>& centroids, int first, int count) {
  const int id = static_cast<int>(m_nodes.size());
  m_nodes.emplace_back();
  // Bounds of the vertices (the sphere must hold every point of every polygon) and of the centroids
  // (which the split sorts).
  Bounds3 box, cbox;
  double area = 0;
  for (int i = first; i < first + count; ++i) {
    const Polygon& p = scene.polygons[m_order[i]];
    for (const Vec3& v : p.vertices) box.extend(v);
    cbox.extend(centroids[m_order[i]]);
    area += p.area;
  }
  ClusterNode node;
  node.lo = box.lo;
  node.hi = box.hi;
  node.centre = box.center();
  node.radius = 0.5 * length(box.diagonal());
  node.area = area;
  node.first = first;
  node.count = count;
  if (count > 1) {
    // Median split of the centroids along the longest axis of their box.
    const Vec3 d = cbox.diagonal();
    const int axis = d.x >= d.y && d.x >= d.z ? 0 : (d.y >= d.z ? 1 : 2);
    const int half = count / 2;
    std::nth_element(m_order.begin() + first, m_order.begin() + first + half, m_order.begin() + first + count,
                     [&](int a, int b) {
                       const double ca = axisOf(centroids[a], axis), cb = axisOf(centroids[b], axis);
                       return ca != cb ? ca < cb : a < b;
                     });
    node.left = build(scene, centroids, first, half);
    node.right = build(scene, centroids, first + half, count - half);
  }
  node.parent = m_nodes[id].parent;
  m_nodes[id] = node;
  if (node.left >= 0) m_nodes[node.left].parent = m_nodes[node.right].parent = id;
  return id;
}

double ClusterTree::transferBound(int a, int b) const {
  // Solid angle of a's bounding sphere seen from the nearest point of b's: 2π (1 − √(1 − R²/D²)).
  const ClusterNode& na = m_nodes[a];
  const ClusterNode& nb = m_nodes[b];
  const double d = length(na.centre - nb.centre) - nb.radius;
  if (d <= na.radius * (1 + 1e-9)) return 1;
  const double s = na.radius / d;
  const double omega = 2 * std::numbers::pi * (1 - std::sqrt(1 - s * s));
  return std::min(1.0, omega / std::numbers::pi);
}

void ClusterTree::buildCones(const Scene& scene) {
  constexpr double kFull = std::numbers::pi;
  for (int k = nodeCount() - 1; k >= 0; --k) {  // parents are stored before their children
    ClusterNode& nd = m_nodes[k];
    if (nd.isLeaf()) {
      const Polygon& p = scene.polygons[polygonOf(k)];
      nd.coneAxis = p.normal;
      nd.coneAngle = 0;
      nd.axisArea = axisWeights(p.normal, p.area);
      continue;
    }
    for (int i = 0; i < 6; ++i) nd.axisArea[i] = m_nodes[nd.left].axisArea[i] + m_nodes[nd.right].axisArea[i];
    // The smallest cone holding both children's cones (each given by axis and half-angle)
    const ClusterNode& l = m_nodes[nd.left];
    const ClusterNode& r = m_nodes[nd.right];
    if (l.coneAngle >= kFull || r.coneAngle >= kFull) {
      nd.coneAngle = kFull;
      continue;
    }
    // acos loses about 1.5e-8 rad next to 1: the margin keeps every normal inside despite it
    constexpr double kMargin = 1e-7;
    const double delta = std::acos(std::clamp(dot(l.coneAxis, r.coneAxis), -1.0, 1.0)) + kMargin;
    if (delta + r.coneAngle <= l.coneAngle) {
      nd.coneAxis = l.coneAxis;
      nd.coneAngle = l.coneAngle;
    } else if (delta + l.coneAngle <= r.coneAngle) {
      nd.coneAxis = r.coneAxis;
      nd.coneAngle = r.coneAngle;
    } else {
      const double angle = 0.5 * (l.coneAngle + delta + r.coneAngle);
      const double sinDelta = std::sin(delta);
      if (angle >= kFull || sinDelta < 1e-6) {
        nd.coneAngle = kFull;
        continue;
      }
      // Rotate l's axis towards r's by angle − l.coneAngle in their common plane
      const double t = angle - l.coneAngle;
      const Vec3 axis = l.coneAxis * (std::sin(delta - t) / sinDelta) + r.coneAxis * (std::sin(t) / sinDelta);
      nd.coneAxis = normalize(axis);
      // A margin for the rounding of the rotation (the bound must hold for every normal)
      nd.coneAngle = std::min(kFull, angle + kMargin);
    }
  }
}

double ClusterTree::maxCosine(int n, const Vec3& w, double spread, const Vec3& lo, const Vec3& hi, double gap) const {
  const ClusterNode& nd = m_nodes[n];
  if (nd.coneAngle >= std::numbers::pi) return 1;
  const double between = std::acos(std::clamp(dot(nd.coneAxis, w), -1.0, 1.0));
  const double closest = between - nd.coneAngle - spread;
  if (closest >= 0.5 * std::numbers::pi) return 0;
  double c = closest <= 0 ? 1.0 : std::cos(closest);
  if (nd.coneAngle < 0.05) {
    // Nearly parallel polygons, normals ν within θ of u: ν·(x − y) ≤ u·(x − y) + θ |x − y|, and
    // u·(x − y) ≤ max_{x ∈ other box} u·x − min_{y ∈ n's box} u·y, |x − y| ≥ gap
    const Vec3& u = nd.coneAxis;
    auto support = [&](const Vec3& l, const Vec3& h, double sign) {  // max over the box of sign · u·x
      return std::max(sign * u.x * l.x, sign * u.x * h.x) + std::max(sign * u.y * l.y, sign * u.y * h.y) +
             std::max(sign * u.z * l.z, sign * u.z * h.z);
    };
    const double extent = support(lo, hi, 1) + support(nd.lo, nd.hi, -1);
    c = std::min(c, std::max(0.0, extent) / gap + nd.coneAngle);
  }
  return c;
}

ClusterTree::PairGeometry ClusterTree::pairGeometry(int a, int b) const {
  PairGeometry g;
  g.sphere = transferBound(a, b);
  const ClusterNode& na = m_nodes[a];
  const ClusterNode& nb = m_nodes[b];
  const Vec3 between = na.centre - nb.centre;  // from b to a
  const double d = length(between);
  g.gap = d - na.radius - nb.radius;
  g.separated = g.gap > 1e-9 * d && g.sphere < 1;
  if (!g.separated) return g;
  g.w = between / d;
  // Every direction from a point of b's sphere to a point of a's is within spread of w
  g.spread = std::asin(std::min(1.0, (na.radius + nb.radius) / d));
  g.cosB = maxCosine(b, g.w, g.spread, na.lo, na.hi, g.gap);
  if (g.cosB > 0) g.cosA = maxCosine(a, -g.w, g.spread, nb.lo, nb.hi, g.gap);  // no bound needs it otherwise
  return g;
}

double ClusterTree::orientedTransferBound(int a, int b) const {
  const PairGeometry g = pairGeometry(a, b);
  if (!g.separated) return g.sphere;
  if (g.cosB <= 0) return 0;
  const double omega = g.sphere * std::numbers::pi;  // transferBound is Ω/π (below 1 here)
  return std::min(g.sphere, g.cosB / std::numbers::pi * std::min(omega, g.cosA * m_nodes[a].area / (g.gap * g.gap)));
}

std::array<double, 6> axisWeights(const Vec3& normal, double weight) {
  return {weight * std::max(0.0, normal.x), weight * std::max(0.0, -normal.x), weight * std::max(0.0, normal.y),
          weight * std::max(0.0, -normal.y), weight * std::max(0.0, normal.z), weight * std::max(0.0, -normal.z)};
}

double ClusterTree::orientedPowerBound(int a, int b, double phiB, const std::array<double, 6>& axisPowerB) const {
  const PairGeometry g = pairGeometry(a, b);
  if (!g.separated) return phiB * g.sphere;
  if (g.cosB <= 0) return 0;
  const ClusterNode& na = m_nodes[a];
  // The intensity towards a (times π): by b's cone, and by its polygons' axis components
  const double intensity = std::min(phiB * g.cosB, dot6(axisPowerB, axisReach(g.w, g.spread)));
  // The solid angle a subtends from any point of b: its sphere's, and its projected area over g²
  const double projected = std::min(g.cosA * na.area, dot6(na.axisArea, axisReach(-g.w, g.spread)));
  const double omega = g.sphere * std::numbers::pi;
  return std::min(phiB * g.sphere, intensity / std::numbers::pi * std::min(omega, projected / (g.gap * g.gap)));
}

int ClusterTree::pickPolygon(int n, double u) const {
  const ClusterNode& nd = m_nodes[n];
  const double target = m_areaPrefix[nd.first] + u * nd.area;
  const auto begin = m_areaPrefix.begin() + nd.first + 1, end = m_areaPrefix.begin() + nd.first + nd.count;
  const int k = static_cast<int>(std::upper_bound(begin, end, target) - begin);
  return m_order[nd.first + std::min(k, nd.count - 1)];
}

int ClusterTree::pickEmitter(int n, double u) const {
  const ClusterNode& nd = m_nodes[n];
  const double target = m_emitPrefix[nd.first] + u * emittedWeight(n);
  const auto begin = m_emitPrefix.begin() + nd.first + 1, end = m_emitPrefix.begin() + nd.first + nd.count;
  int k = std::min(static_cast<int>(std::upper_bound(begin, end, target) - begin), nd.count - 1);
  // Rounding can land on a polygon of zero weight just before an emitter: step onto the emitter
  while (k < nd.count - 1 && !(m_emitPrefix[nd.first + k + 1] > m_emitPrefix[nd.first + k])) ++k;
  return m_order[nd.first + k];
}

double ClusterTree::transfer(const Mesh& mesh, const RayCaster& caster, int a, int b, int samples, uint64_t seed,
                             long* rays, bool emitted, std::vector<ClusterSample>* sources) const {
  if (sources) sources->clear();
  if (emitted && !(emittedWeight(b) > 0)) return 0;
  // Point pairs (x, y): polygon by area (the u coordinate stratified), point uniform in it; the kernel
  // cos⁺θ_x cos⁺θ_y / (π r²) at each, times the visibility of the segment x → y.
  const Scene& scene = mesh.scene();
  Rng rng(mixSeed(seed, static_cast<uint64_t>(a), static_cast<uint64_t>(b) + (emitted ? 0x656d6974ULL : 0x636c7573ULL)));
  std::vector<Segment> segments;
  std::vector<double> kernels;
  segments.reserve(samples);
  kernels.reserve(samples);
  for (int k = 0; k < samples; ++k) {
    const int pa = pickPolygon(a, (k + rng.uniform()) / samples);
    const double ub = (k + rng.uniform()) / samples;
    const int pb = emitted ? pickEmitter(b, ub) : pickPolygon(b, ub);
    const Vec3 x = mesh.samplePoint(mesh.root(pa), rng.uniform(), rng.uniform());
    const Vec3 y = mesh.samplePoint(mesh.root(pb), rng.uniform(), rng.uniform());
    const Vec3 d = y - x;
    const double r2 = lengthSquared(d);
    const double cx = dot(scene.polygons[pa].normal, d), cy = -dot(scene.polygons[pb].normal, d);
    if (!(r2 > 0) || cx <= 0 || cy <= 0) continue;  // the pair cannot exchange light: kernel 0
    kernels.push_back(cx * cy / (std::numbers::pi * r2 * r2));
    segments.push_back({x, y, pa, pb});
  }
  if (segments.empty()) return 0;
  std::unique_ptr<bool[]> out(new bool[segments.size()]);
  caster.occluded(std::span<const Segment>(segments), std::span<bool>(out.get(), segments.size()));
  if (rays) *rays += static_cast<long>(segments.size());
  double sum = 0;
  for (size_t i = 0; i < segments.size(); ++i) sum += out[i] ? 0.0 : kernels[i];
  // The kernel is singular where the two nodes come close: a few samples there can overshoot any
  // physical value. The fraction of b's power reaching a, A_a · transfer, is at most transferBound.
  const double mean = sum / samples;
  const double clamped = std::min(mean, transferBound(a, b) / m_nodes[a].area);
  if (sources && mean > 0) {
    const double scale = m_nodes[b].area / samples * (clamped / mean);
    for (size_t i = 0; i < segments.size(); ++i)
      if (!out[i]) sources->push_back({segments[i].ignoreB, static_cast<float>(kernels[i] * scale)});
    std::sort(sources->begin(), sources->end(),
              [](const ClusterSample& x, const ClusterSample& y) { return x.polygon < y.polygon; });
    size_t w = 0;
    for (size_t i = 0; i < sources->size(); ++i) {
      if (w > 0 && (*sources)[w - 1].polygon == (*sources)[i].polygon) (*sources)[w - 1].weight += (*sources)[i].weight;
      else (*sources)[w++] = (*sources)[i];
    }
    sources->resize(w);
  }
  return clamped;
}

}  // namespace penumbra
