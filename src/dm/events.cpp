#include "dm/events.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <span>

#include <tbb/parallel_for.h>

#include "core/timer.h"
#include "dm/eee.h"
#include "dm/events_internal.h"
#include "geometry/form_factor.h"
#include "geometry/polygon.h"
#include "geometry/predicates.h"
#include "geometry/tolerances.h"
#include "geometry/vec2.h"

namespace penumbra {

const char* toString(DmEventType t) {
  switch (t) {
    case DmEventType::kBoundary: return "boundary";
    case DmEventType::kVE: return "VE";
    case DmEventType::kEV: return "EV";
    case DmEventType::kEVNonSource: return "EV_non_source";
    case DmEventType::kEEE: return "EEE";
    case DmEventType::kDegenerate: return "degenerate";
  }
  return "?";
}

namespace dm {

std::vector<Vec3> LightContext::clipToLightFront(const std::vector<Vec3>& v) const {
  const size_t n = v.size();
  auto side = [&](const Vec3& p) {
    const double f = lightPlane.value(p);
    return f < -touch ? -1 : (f > touch ? 1 : 0);
  };
  bool behind = false;
  for (const Vec3& p : v) behind = behind || side(p) < 0;
  if (!behind) return v;
  std::vector<Vec3> out;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = v[(i + n - 1) % n];
    const Vec3& b = v[i];
    const int sa = side(a), sb = side(b);
    if (sa * sb < 0) {
      const bool aFirst = std::array{a.x, a.y, a.z} < std::array{b.x, b.y, b.z};
      const Vec3& p = aFirst ? a : b;
      const Vec3& q = aFirst ? b : a;
      const double fp = lightPlane.value(p), fq = lightPlane.value(q);
      out.push_back(lerp(p, q, fp / (fp - fq)));
    }
    if (sb >= 0) out.push_back(b);
  }
  return out;
}

LightContext::LightContext(const Scene& scene_, int light_) : scene(scene_), light(light_) {
  const Polygon& L = scene.polygons[light];
  lightVertices = L.vertices;
  lightPlane = {L.normal, dot(L.normal, L.vertices[0])};
  const Bounds3 box = scene.bounds();
  scale = length(box.diagonal());
  touch = tol::kTouch * scale;
  eeeTouch = tol::kEeeTouch * scale;

  // The light's plane as the oracle decides it: a coordinate plane when every light vertex has the same
  // coordinate along the normal's dominant axis, else the plane through the first vertex
  const int axis = AxisFrame::unoriented(L.normal).drop;
  bool axisAligned = true;
  for (const Vec3& v : L.vertices) axisAligned &= v[axis] == L.vertices[0][axis];
  const auto strictlyInFrontOfLight = [&](const Vec3& v) {
    if (axisAligned) return L.normal[axis] > 0 ? v[axis] > L.vertices[0][axis] : v[axis] < L.vertices[0][axis];
    return planeSide(L.normal, L.vertices[0], v) > 0;
  };

  // Occluders: every polygon but the light, except those lying in the light's plane or behind it
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p) {
    if (p == light) continue;
    const Polygon& P = scene.polygons[p];
    bool front = false, off = false;
    for (const Vec3& v : P.vertices) {
      const double f = lightPlane.value(v);
      front |= f > touch;
      off |= std::fabs(f) > touch;
    }
    if (!off || !front) continue;
    Occluder o;
    o.polygon = p;
    // Only the part in front of the light occludes a line from it. A polygon crossing the light's plane
    // (a wall through the light, a box set into the ceiling) is clipped to that part: the cut along the
    // light's plane is an edge of the occluder as the light sees it, which generates events as any
    // other edge does (the oracle names it by the occluder's trace on the light). The crossing point is
    // computed from the lexicographically smaller end so that faces sharing an edge get the same double.
    o.vertices = clipToLightFront(P.vertices);
    o.plane = {P.normal, dot(P.normal, P.vertices[0])};
    for (const Vec3& v : P.vertices) o.box.extend(v);
    occluders.push_back(std::move(o));
  }

  // Receivers: non-emitters with part of them in front of the light and part of the light in front
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p) {
    if (p == light || scene.isLight(p)) continue;
    const Polygon& P = scene.polygons[p];
    Receiver r;
    r.polygon = p;
    r.plane = {P.normal, dot(P.normal, P.vertices[0])};
    // A receiver with no vertex strictly in front of the light's plane (a ceiling panel exactly in the
    // plane of a flush light) sees the light edge-on or from behind at every point: nothing reaches it,
    // as the oracle answers at points not strictly in front (stress seed 187: a rotated scene whose
    // ceiling panel kept the light's z exactly). Decided exactly, like the oracle: by the coordinate for
    // a light in a coordinate plane, else by the sign of n·(v − l0).
    bool inFront = false;
    for (const Vec3& v : P.vertices) inFront |= strictlyInFrontOfLight(v);
    if (!inFront) continue;
    r.front = clipToHalfSpace(P.vertices, L.vertices[0], L.normal);
    r.sPrime = clipToHalfSpace(L.vertices, P.vertices[0], P.normal);
    if (r.front.size() < 3 || r.sPrime.size() < 3) continue;
    const double diam = polygonDiameter(P.vertices);
    if (polygonArea(r.front) <= tol::kDegenerateArea * diam * diam) continue;
    if (polygonArea(r.sPrime) <= tol::kNegligibleSourceArea * scale * scale) continue;
    for (const Vec3& v : L.vertices) r.straddles |= r.plane.value(v) < -touch;
    receivers.push_back(std::move(r));
  }
  receiverOfPolygon.assign(scene.polygons.size(), -1);
  for (int r = 0; r < static_cast<int>(receivers.size()); ++r) receiverOfPolygon[receivers[r].polygon] = r;
  // Coplanar receivers overlap only where their boxes do: a sweep over the boxes sorted by their low x
  // (pairs whose boxes meet, not all pairs), then the in-plane test both ways
  coplanarReceivers.assign(receivers.size(), {});
  {
    const int nr = static_cast<int>(receivers.size());
    std::vector<Bounds3> rbox(nr);
    std::vector<int> order(nr);
    for (int r = 0; r < nr; ++r) {
      for (const Vec3& v : scene.polygons[receivers[r].polygon].vertices) rbox[r].extend(v);
      order[r] = r;
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) { return rbox[a].lo.x < rbox[b].lo.x || (rbox[a].lo.x == rbox[b].lo.x && a < b); });
    const auto inPlaneOf = [&](int q, int r) {
      for (const Vec3& v : scene.polygons[receivers[q].polygon].vertices)
        if (!(std::fabs(receivers[r].plane.value(v)) <= touch)) return false;
      return true;
    };
    for (int i = 0; i < nr; ++i)
      for (int j = i + 1; j < nr && rbox[order[j]].lo.x <= rbox[order[i]].hi.x + touch; ++j) {
        const int r = order[i], q = order[j];
        if (rbox[q].lo.y > rbox[r].hi.y + touch || rbox[r].lo.y > rbox[q].hi.y + touch || rbox[q].lo.z > rbox[r].hi.z + touch ||
            rbox[r].lo.z > rbox[q].hi.z + touch || dot(receivers[q].plane.n, receivers[r].plane.n) <= 0)
          continue;
        if (inPlaneOf(q, r)) coplanarReceivers[r].push_back(q);
        if (inPlaneOf(r, q)) coplanarReceivers[q].push_back(r);
      }
    for (auto& list : coplanarReceivers) std::sort(list.begin(), list.end());
  }

  // Canonical vertices and edges of the occluders
  std::map<std::array<double, 3>, int> vertexId;
  std::map<std::pair<int, int>, int> edgeId;
  auto vid = [&](const Vec3& v) {
    auto [it, inserted] = vertexId.try_emplace({v.x, v.y, v.z}, static_cast<int>(vertices.size()));
    if (inserted) vertices.push_back(v);
    return it->second;
  };
  for (int o = 0; o < static_cast<int>(occluders.size()); ++o) {
    const auto& v = occluders[o].vertices;
    for (size_t i = 0; i < v.size(); ++i) {
      int a = vid(v[i]), b = vid(v[(i + 1) % v.size()]);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      auto [it, inserted] = edgeId.try_emplace({a, b}, static_cast<int>(edges.size()));
      if (inserted) edges.push_back({a, b, {}});
      edges[it->second].occluders.push_back(o);
    }
  }
  occluderEdges.resize(occluders.size());
  for (int o = 0; o < static_cast<int>(occluders.size()); ++o) {
    const auto& v = occluders[o].vertices;
    for (size_t i = 0; i < v.size(); ++i) {
      int a = vertexId.at({v[i].x, v[i].y, v[i].z}), b = vertexId.at({v[(i + 1) % v.size()].x, v[(i + 1) % v.size()].y, v[(i + 1) % v.size()].z});
      if (a > b) std::swap(a, b);
      occluderEdges[o].push_back(a == b ? -1 : edgeId.at({a, b}));
    }
  }
  vertexEdges.assign(vertices.size(), {});
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    vertexEdges[edges[e].a].push_back(e);
    vertexEdges[edges[e].b].push_back(e);
  }

  // Silhouette culling: an edge between exactly two faces of a convex dihedral generates nothing if the
  // whole light is in front of both faces or behind both (every line from the light through it enters
  // the solid there)
  for (Edge& e : edges) {
    e.potential = true;
    if (e.occluders.size() != 2) continue;
    const Occluder& p1 = occluders[e.occluders[0]];
    const Occluder& p2 = occluders[e.occluders[1]];
    auto farthest = [&](const Occluder& from, const Occluder& of) {
      double best = 0;
      for (const Vec3& v : of.vertices) {
        const double f = from.plane.value(v);
        if (std::fabs(f) > std::fabs(best)) best = f;
      }
      return best;
    };
    const bool convex = farthest(p1, p2) < -touch && farthest(p2, p1) < -touch;
    if (!convex) continue;
    bool allFront = true, allBack = true;
    for (const Vec3& s : lightVertices) {
      const double f1 = p1.plane.value(s), f2 = p2.plane.value(s);
      allFront &= f1 > touch && f2 > touch;
      allBack &= f1 < -touch && f2 < -touch;
    }
    if (allFront || allBack) e.potential = false;
  }
  vertexPotential.assign(vertices.size(), false);
  for (size_t v = 0; v < vertices.size(); ++v)
    for (int e : vertexEdges[v]) vertexPotential[v] = vertexPotential[v] || edges[e].potential;
  for (size_t e = 0; e < edges.size(); ++e)
    if (edges[e].potential && std::fabs(lightPlane.value(vertices[edges[e].a])) <= touch &&
        std::fabs(lightPlane.value(vertices[edges[e].b])) <= touch)
      edgesInLightPlane.push_back(static_cast<int>(e));
  buildCulling();
}

void LightContext::blockersInPlane(const Plane& pi, std::vector<Blocker>& out) const {
  out.clear();
  thread_local std::vector<int> near;
  occluderTree.nearPlane(pi, touch + cullPad, near);
  for (int o : near) {
    // Missing the plane, lying in it or touching it along the boundary only: no line crosses it
    Vec3 A, B;
    bool crosses = false;
    if (!cutPolygon(occluders[o].vertices, pi, touch, A, B, &crosses) || !crosses) continue;
    const Vec3 A0 = A, B0 = B;
    if (!clipSegment(A, B, lightPlane, touch)) continue;
    // Which polygon edges cross the plane at the cut's ends (for EEE tagging)
    Blocker b{o, A, B, -1, -1};
    const auto& v = occluders[o].vertices;
    for (size_t i = 0; i < v.size(); ++i) {
      const Vec3& p = v[i];
      const Vec3& q = v[(i + 1) % v.size()];
      const double fp = pi.value(p), fq = pi.value(q);
      if (!((fp > touch && fq < -touch) || (fp < -touch && fq > touch))) continue;
      const Vec3 x = lerp(p, q, fp / (fp - fq));
      if (A == A0 && lengthSquared(x - A) <= touch * touch) b.edgeA = occluderEdges[o][i];
      if (B == B0 && lengthSquared(x - B) <= touch * touch) b.edgeB = occluderEdges[o][i];
    }
    out.push_back(b);
  }
}

/// The pencils whose critical lines through a third edge's crossing tag EEE triples: VE, EV, non-source
/// EV, and the pencils centred where an edge in the light's plane crosses a light edge (generator
/// (edge, −1, −6)).
static bool tagsEee(const DmGenerator& gen) {
  return gen.type == DmEventType::kVE || gen.type == DmEventType::kEV || gen.type == DmEventType::kEVNonSource ||
         (gen.type == DmEventType::kDegenerate && gen.c == -6);
}

/// Traces one pencil of critical lines (centre c, in the plane of c and the generator segment g) on
/// every receiver. `sigma`: the chord of the light in the pencil's plane (unused when c is on the
/// light). Returns the number of trace pieces.
int LightContext::tracePencil(const Vec3& c, bool /*centreOnLight*/, const Vec3& g0, const Vec3& g1,
                              const Vec3* sigma, DmGenerator gen, EventSet& out,
                              std::vector<Blocker>& blockers) const {
  Vec3 normal = cross(g0 - c, g1 - c);
  const double nl = length(normal);
  if (nl <= touch * std::max(length(g0 - c), length(g1 - c))) return 0;
  normal = normal / nl;
  Pencil pencil;
  pencil.c = c;
  pencil.touch = touch;
  const Vec3 mid = sigma ? (sigma[0] + sigma[1]) * 0.5 : (g0 + g1) * 0.5;
  pencil.e0 = normalize(mid - c);
  pencil.e1 = cross(normal, pencil.e0);
  Intervals base = pencil.seen(g0, g1);
  if (sigma) base = intersect(base, pencil.seen(sigma[0], sigma[1]));
  if (base.empty()) return 0;

  const Plane pi{normal, dot(normal, c)};
  bool haveBlockers = false;
  int pieces = 0;
  int genId = -1;
  thread_local std::vector<int> cut;  // the receivers whose front part may meet the pencil's plane
  receiverTree.nearPlane(pi, touch + cullPad, cut);
  for (int ri : cut) {
    const Receiver& r = receivers[ri];
    const double fc = r.plane.value(c);
    if (fc <= touch) continue;  // centre in or behind the receiver's plane: no line reaches it beyond c
    Vec3 rho0, rho1;
    if (!cutPolygon(r.front, pi, touch, rho0, rho1)) continue;
    Vec3 h0 = g0, h1 = g1;
    if (!clipSegment(h0, h1, r.plane, touch)) continue;
    Intervals d = intersect(base, pencil.seen(h0, h1));
    if (sigma) {
      Vec3 s0 = sigma[0], s1 = sigma[1];
      if (!clipSegment(s0, s1, r.plane, touch)) continue;
      d = intersect(d, pencil.seen(s0, s1));
    }
    if (d.empty()) continue;
    d = intersect(d, pencil.seen(rho0, rho1));
    if (d.empty()) continue;

    // 1D visibility in the wedge plane: remove the lines crossing an occluder between light and receiver
    if (!haveBlockers) {
      blockersInPlane(pi, blockers);
      haveBlockers = true;
    }
    for (const Blocker& b : blockers) {
      const Occluder& o = occluders[b.occluder];
      if (o.polygon == r.polygon) continue;
      Vec3 A = b.a, B = b.b;
      if (!clipSegment(A, B, r.plane, touch)) continue;
      // Touching the critical lines only at a generator: along the generator edge, or through the centre
      if (distanceToLine(A, g0, g1) <= touch && distanceToLine(B, g0, g1) <= touch) continue;
      if (distanceToLine(c, A, B) <= touch) continue;
      // Lying in the receiver's plane: meets the lines at their receiver end only
      if (std::fabs(r.plane.value(A)) <= touch && std::fabs(r.plane.value(B)) <= touch) continue;
      for (const auto& [lo, hi] : pencil.seen(A, B)) subtractOpen(d, lo + tol::kAngleMargin, hi - tol::kAngleMargin);
      if (d.empty()) break;
    }
    if (d.empty()) continue;

    // EEE seeds: an occluder edge crossing the wedge plane where the critical line is unobstructed
    // starts EEE surfaces through this line
    if (tagsEee(gen)) {
      for (const Blocker& b : blockers)
        for (int k = 0; k < 2; ++k) {
          const int e2 = k == 0 ? b.edgeA : b.edgeB;
          if (e2 < 0 || !edges[e2].potential) continue;
          const double phi = pencil.angle(k == 0 ? b.a : b.b);
          bool seen = false;
          for (const auto& [lo, hi] : d) seen = seen || (phi >= lo - tol::kAngleSlack && phi <= hi + tol::kAngleSlack);
          if (!seen) continue;
          tagCrossing(gen, e2, c, k == 0 ? b.a : b.b);
        }
    }

    // Trace: the lines' crossings with the receiver's plane
    DmGenerator g = gen;
    if (g.type == DmEventType::kVE && std::fabs(r.plane.value(g0)) <= touch && std::fabs(r.plane.value(g1)) <= touch)
      g.type = DmEventType::kDegenerate;
    for (const auto& [lo, hi] : d) {
      if (!(hi - lo > tol::kEmptyInterval)) continue;
      auto at = [&](double phi) {
        const Vec3 dir = pencil.e0 * std::cos(phi) + pencil.e1 * std::sin(phi);
        const double t = (r.plane.d - dot(r.plane.n, c)) / dot(r.plane.n, dir);
        return c + dir * t;
      };
      const Vec3 pa = at(lo), pb = at(hi);
      if (lengthSquared(pa - pb) == 0) continue;
      if (genId < 0 || out.generators[genId].type != g.type) {
        genId = static_cast<int>(out.generators.size());
        out.generators.push_back(g);
        out.counts.surfaces[static_cast<int>(g.type)]++;
      }
      out.traces[ri].push_back({pa, pb, genId});
      out.counts.traces[static_cast<int>(g.type)]++;
      ++pieces;
    }
  }
  if (tagsEee(gen))
    tagUnobstructedCrossings(pencil, pi, base, g0, g1, gen, blockers, haveBlockers);
  return pieces;
}

/// EEE seeds that do not depend on the receivers: an occluder edge e2 crossing the pencil's plane inside
/// the wedge, where the critical line is unobstructed from the light to the farthest of its centre, its
/// generator point and the crossing, starts an EEE surface through that line, whatever the line reaches
/// beyond. The tags made while tracing on each receiver need the line to reach that receiver; the lines
/// of an EEE surface through an edge's end may all pass below a wall whose lines further along the
/// surface reach it (stress seed 270: a light box's bottom end, a ceiling edge beside a flush light; the
/// surface lit a quarter of the wall and was never traced). The tracer decides where its lines are valid.
void LightContext::tagUnobstructedCrossings(const Pencil& pencil, const Plane& pi, const Intervals& base, const Vec3& g0,
                                            const Vec3& g1, DmGenerator gen, std::vector<Blocker>& blockers,
                                            bool haveBlockers) const {
  if (!haveBlockers) blockersInPlane(pi, blockers);
  const Vec3& c = pencil.c;
  const Vec3& pn = pi.n;
  // The parameter t along c + t·dir where the line meets the line through A and B (in the plane), and
  // the parameter s along [A, B]
  const auto meet = [&](const Vec3& dir, const Vec3& A, const Vec3& B, double& t, double& s) {
    const Vec3 ab = B - A;
    const double den = dot(cross(dir, ab), pn);
    if (den == 0) return false;
    t = dot(cross(A - c, ab), pn) / den;
    s = dot(cross(A - c, dir), pn) / den;
    return true;
  };
  for (const Blocker& b : blockers)
    for (int k = 0; k < 2; ++k) {
      const int e2 = k == 0 ? b.edgeA : b.edgeB;
      if (e2 < 0 || !edges[e2].potential) continue;
      const Vec3 q = k == 0 ? b.a : b.b;
      const double phi = pencil.angle(q);
      bool inWedge = false;
      for (const auto& [lo, hi] : base) inWedge = inWedge || (phi >= lo && phi <= hi);
      if (!inWedge) continue;
      const Vec3 dir = pencil.e0 * std::cos(phi) + pencil.e1 * std::sin(phi);
      const double den = dot(lightPlane.n, dir);
      if (den == 0) continue;
      const double tl = (lightPlane.d - dot(lightPlane.n, c)) / den;
      double tg = 0, sg = 0;
      if (!meet(dir, g0, g1, tg, sg)) tg = 0;
      const double tq = dot(q - c, dir);
      const double t0 = std::min({tl, 0.0, tg, tq}), t1 = std::max({tl, 0.0, tg, tq});
      const double slack = touch;  // dir is a unit vector: t is a length
      bool obstructed = false;
      for (const Blocker& o : blockers) {
        double t, s;
        if (!meet(dir, o.a, o.b, t, s)) continue;
        const double len = length(o.b - o.a);
        if (!(len > 0)) continue;
        if (s * len <= touch || (1 - s) * len <= touch) continue;  // at an end of the cut: touching
        if (t <= t0 + slack || t >= t1 - slack) continue;         // beyond the part that matters
        if (std::fabs(t - tq) <= slack || std::fabs(t) <= slack || std::fabs(t - tg) <= slack) continue;  // at a generator
        obstructed = true;
        break;
      }
      if (obstructed) continue;
      tagCrossing(gen, e2, c, q);
    }
}

/// The EEE triples of the critical lines of pencil `gen` (centre c) through occluder edge e2's crossing
/// q: VE (s, e): the light edges at s with e and e2; EV (σ, v): σ, e2 and each edge at v; non-source EV
/// (e, v): e, e2 and each edge at v; a centre on the light also gives the light edges and the edges in
/// the light's plane through it, with the pencil's edge and e2 (the only triples of a crossing centre
/// (e, −1, −6)). Each is tagged with the seed line (c, q − c), once.
void LightContext::tagCrossing(DmGenerator gen, int e2, const Vec3& c, const Vec3& q) const {
  auto tag = [&](int x, int y, int z) {
    if (x == y || y == z || x == z) return;
    std::array<int, 3> t{x, y, z};
    std::sort(t.begin(), t.end());
    if (t[1] < 0) return;  // at most one light edge
    auto& seeds = eeeTags[t];
    const std::pair<Vec3, Vec3> seed{c, q - c};
    // The same line tags a triple once (a centre on the light reaches it through several rules)
    if (seeds.size() < kMaxSeeds && std::find(seeds.begin(), seeds.end(), seed) == seeds.end()) seeds.push_back(seed);
  };
  const int nlv = static_cast<int>(lightVertices.size());
  // A centre on the light (a light vertex, an occluder vertex on the light, the crossing of an edge in
  // the light's plane with a light edge): its lines leave the light from that point, so they are lines
  // of the EEE surfaces of every light edge and every edge in the light's plane through it, with the
  // pencil's edge and e2 (stress seed 122: a wall's top corner on a light edge; the surface of that light
  // edge, a light box's vertical edge and a box top, lit from between the wall and the box, was found by
  // nothing else)
  if (gen.type != DmEventType::kEV && std::fabs(lightPlane.value(c)) <= touch) {
    const int pencilEdge = gen.type == DmEventType::kVE ? gen.b : gen.a;
    const auto through = [&](const Vec3& a, const Vec3& b) {
      const Vec3 ab = b - a;
      const double len2 = dot(ab, ab);
      if (!(len2 > 0)) return false;
      const double t = dot(c - a, ab) / len2;
      return t >= -touch / std::sqrt(len2) && t <= 1 + touch / std::sqrt(len2) && distanceToLine(c, a, b) <= touch;
    };
    if (gen.type != DmEventType::kVE)  // a light vertex's two edges: tagged below
      for (int k = 0; k < nlv; ++k)
        if (through(lightVertices[k], lightVertices[(k + 1) % nlv])) tag(-1 - k, pencilEdge, e2);
    for (int e : edgesInLightPlane)
      if (e != pencilEdge && e != e2 && through(vertices[edges[e].a], vertices[edges[e].b])) tag(e, pencilEdge, e2);
    if (gen.type == DmEventType::kDegenerate) return;
  }
  if (gen.type == DmEventType::kVE) {
    // Lines through light vertex a: light edges a−1 and a
    tag(-1 - gen.a, gen.b, e2);
    tag(-1 - ((gen.a + nlv - 1) % nlv), gen.b, e2);
  } else if (gen.type == DmEventType::kEV) {
    for (int ev : vertexEdges[gen.b])
      if (edges[ev].potential) tag(-1 - gen.a, e2, ev);
  } else {
    for (int ev : vertexEdges[gen.b])
      if (edges[ev].potential) tag(gen.a, e2, ev);
  }
}

/// Two coplanar edges (of one face, or parallel / crossing edges of different occluders): from a point
/// of their plane both project onto one line, so the whole plane is a critical surface (a degenerate
/// EEE whose lines fill the plane). Trace: the receiver chord of the plane, restricted to the in-plane
/// shadows of both edges from the light chord, and to the points from which some line in the plane meets
/// the chord and both edges without crossing an occluder (2D visibility in the plane, decided between
/// consecutive lines through two end points).
/// Appends `part` (traced on its own, generator ids from 0) to `out`.
void mergeInto(EventSet& out, const EventSet& part) {
  const int offset = static_cast<int>(out.generators.size());
  out.generators.insert(out.generators.end(), part.generators.begin(), part.generators.end());
  for (size_t r = 0; r < part.traces.size(); ++r)
    for (DmTrace t : part.traces[r]) {
      t.generator += offset;
      out.traces[r].push_back(t);
    }
  for (int t = 0; t < kDmEventTypes; ++t) {
    out.counts.surfaces[t] += part.counts.surfaces[t];
    out.counts.traces[t] += part.counts.traces[t];
  }
  out.counts.candidates += part.counts.candidates;
}

/// 2D visibility in a critical plane (unit normal n) through receiver rc: the parameter ranges of
/// [lo, hi] along rho0 + rd·t (the receiver's chord in the plane) of the points p from which some line
/// in the plane meets the light chord [s0, s1] and every segment of `through` without crossing a
/// blocker (the occluders' cuts with the plane; polygon `skipPolygon`, the plane's own, excluded).
/// Exact up to rounding: validity along the chord changes only where p is on a line through two end
/// points (of the chord, the segments, the blockers) that meets every window (the chord and the
/// segments), so it is tested once between consecutive such lines. First without blockers: a point from
/// which no line meets the windows sees nothing through them whatever the blockers (most pairs of
/// coplanar edges end here), and [lo, hi] narrows to where some line does. Cost O(m² + c·k) for m end
/// points, c cuts and k blockers near the region.
static std::vector<std::pair<double, double>> visibleAlongChord(const LightContext& ctx, const Receiver& rc,
                                                                const Vec3& n, const Vec3& s0, const Vec3& s1,
                                                                std::span<const std::array<Vec3, 2>> through,
                                                                const std::vector<Blocker>& blockers, const Vec3& rho0,
                                                                const Vec3& rd, double lo, double hi, int skipPolygon) {
  const double touch = ctx.touch;
  std::vector<std::array<Vec3, 2>> windows{{s0, s1}};
  for (const auto& seg : through) windows.push_back(seg);
  // The parameters in (lo, hi) where p is on a line through two of `ends` meeting every window. Where p,
  // u and v are collinear the directions to u and v swap order, which changes the validity only when
  // that direction lies in every window's interval, i.e. when the line through u and v meets every
  // window (closed). A line missing a window by more than kWindowSlack is no cut (the slack errs toward
  // keeping cuts: an extra cut costs one validity test and changes nothing)
  const double windowSlack = tol::kWindowSlack * ctx.scale;
  auto cutsThrough = [&](const std::vector<Vec3>& ends, double tlo, double thi) {
    std::vector<double> cuts{tlo, thi};
    for (size_t u = 0; u < ends.size(); ++u)
      for (size_t v = u + 1; v < ends.size(); ++v) {
        const Vec3 dq = ends[v] - ends[u];
        const double den = dot(cross(rd, dq), n);
        if (std::fabs(den) <= tol::kDivisionFloor) continue;
        const double t = dot(cross(ends[u] - rho0, dq), n) / den;
        if (!(t > tlo && t < thi)) continue;
        const double slack = windowSlack * length(dq);
        bool meetsAll = true;
        for (const auto& w : windows) {
          const double o0 = dot(cross(dq, w[0] - ends[u]), n), o1 = dot(cross(dq, w[1] - ends[u]), n);
          if ((o0 > slack && o1 > slack) || (o0 < -slack && o1 < -slack)) {
            meetsAll = false;
            break;
          }
        }
        if (meetsAll) cuts.push_back(t);
      }
    std::sort(cuts.begin(), cuts.end());
    return cuts;
  };
  auto validAt = [&](double t, const std::vector<std::array<Vec3, 2>>& bl) {
    Pencil pc;
    pc.c = rho0 + rd * t;
    pc.touch = touch;
    const Vec3 toward = (s0 + s1) * 0.5 - pc.c;
    if (length(toward) <= touch) return false;
    pc.e0 = normalize(toward);
    pc.e1 = cross(n, pc.e0);
    Intervals d = pc.seen(s0, s1);
    for (const auto& seg : through) d = intersect(d, pc.seen(seg[0], seg[1]));
    for (const auto& b : bl) {
      if (d.empty()) break;
      for (const auto& [blo, bhi] : pc.seen(b[0], b[1])) subtractOpen(d, blo + tol::kAngleMargin, bhi - tol::kAngleMargin);
    }
    return !d.empty();
  };
  auto piecesOf = [&](const std::vector<double>& cuts, const std::vector<std::array<Vec3, 2>>& bl) {
    std::vector<std::pair<double, double>> pieces;
    for (size_t k = 0; k + 1 < cuts.size(); ++k) {
      if (!(cuts[k + 1] > cuts[k])) continue;
      if (!validAt(0.5 * (cuts[k] + cuts[k + 1]), bl)) continue;
      if (!pieces.empty() && pieces.back().second == cuts[k]) pieces.back().second = cuts[k + 1];
      else pieces.push_back({cuts[k], cuts[k + 1]});
    }
    return pieces;
  };
  std::vector<Vec3> ends;
  for (const auto& w : windows) ends.push_back(w[0]), ends.push_back(w[1]);
  {
    // Without blockers: where any line meets the windows
    const auto open = piecesOf(cutsThrough(ends, lo, hi), {});
    if (open.empty()) return {};
    lo = open.front().first;
    hi = open.back().second;
  }
  std::vector<std::array<Vec3, 2>> bl;
  {
    // Blockers that can matter: near the region spanned by the chord, the segments and the trace
    Bounds3 hull;
    for (const Vec3& v : {s0, s1, rho0 + rd * lo, rho0 + rd * hi}) hull.extend(v);
    for (const auto& seg : through) hull.extend(seg[0]), hull.extend(seg[1]);
    for (const Blocker& b : blockers) {
      const int poly = ctx.occluders[b.occluder].polygon;
      if (poly == rc.polygon || poly == skipPolygon) continue;
      Vec3 A = b.a, B = b.b;
      if (!clipSegment(A, B, rc.plane, touch)) continue;
      if (std::fabs(rc.plane.value(A)) <= touch && std::fabs(rc.plane.value(B)) <= touch) continue;
      bool generator = false;
      for (const auto& seg : through)
        generator = generator || (distanceToLine(A, seg[0], seg[1]) <= touch && distanceToLine(B, seg[0], seg[1]) <= touch);
      if (generator) continue;
      Bounds3 bb;
      bb.extend(A);
      bb.extend(B);
      bool overlaps = true;
      for (int k = 0; k < 3; ++k) overlaps = overlaps && bb.lo[k] <= hull.hi[k] + touch && bb.hi[k] >= hull.lo[k] - touch;
      if (overlaps) bl.push_back({A, B});
    }
  }
  for (const auto& b : bl) ends.push_back(b[0]), ends.push_back(b[1]);
  return piecesOf(cutsThrough(ends, lo, hi), bl);
}

/// Narrows [lo, hi] (parameters along the receiver chord rho0 + t·rd, rl2 = |rd|²) to the in-plane
/// shadow of both edges e[0], e[1] from the light chord [s0, s1]: the hull of where the lines from the
/// chord's ends through each edge's ends meet the receiver's plane. An edge with an end not strictly
/// nearer to the plane than the light (so a line misses it) does not narrow it.
static void inPlaneShadow(const Plane& plane, const Vec3& s0, const Vec3& s1, const Vec3 (&e)[2][2],
                          const Vec3& rho0, const Vec3& rd, double rl2, double touch, double& lo, double& hi) {
  for (int k = 0; k < 2 && lo < hi; ++k) {
    double elo = INFINITY, ehi = -INFINITY;
    bool unbounded = false;
    for (const Vec3& l : {s0, s1})
      for (const Vec3& w : {e[k][0], e[k][1]}) {
        const double fl = plane.value(l), fw = plane.value(w);
        if (!(fl - fw > touch)) {
          unbounded = true;
          continue;
        }
        const Vec3 q = l + (w - l) * (fl / (fl - fw));
        const double t = dot(q - rho0, rd) / rl2;
        elo = std::min(elo, t);
        ehi = std::max(ehi, t);
      }
    if (unbounded) continue;
    lo = std::max(lo, elo - tol::kAngleSlack);
    hi = std::min(hi, ehi + tol::kAngleSlack);
  }
}

/// traceCoplanarPairs for the first edges begin..end−1 (one parallel chunk), into `out`.
static void traceCoplanarChunk(const LightContext& ctx, const std::vector<std::array<Vec3, 2>>& clipped,
                               const std::vector<bool>& usable, int begin, int end, EventSet& out) {
  const double touch = ctx.touch;
  out.traces.resize(ctx.receivers.size());
  std::vector<Blocker> blockers;
  std::vector<int> wedge, cut;
  for (int i = begin; i < end; ++i) {
    if (!usable[i]) continue;
    const Vec3 a0 = clipped[i][0], a1 = clipped[i][1];
    const Vec3 d1 = a1 - a0;
    const double l1 = length(d1);
    if (l1 <= touch) continue;
    // The edges that may lie in a plane through this one that cuts the light
    ctx.edgeTree.inLineWedge(a0, d1, ctx.lightVertices, touch + ctx.cullPad, ctx.cullPad * ctx.scale, wedge);
    for (int j : wedge) {
      if (j <= i || !usable[j]) continue;
      const Vec3 b0 = clipped[j][0], b1 = clipped[j][1];
      // Coplanar, not collinear
      const Vec3 r = distanceToLine(b0, a0, a1) > distanceToLine(b1, a0, a1) ? b0 : b1;
      Vec3 n = cross(d1, r - a0);
      const double nl = length(n);
      if (nl <= touch * l1) continue;
      n = n / nl;
      if (std::fabs(dot(n, b0 - a0)) > touch || std::fabs(dot(n, b1 - a0)) > touch) continue;
      const Plane pi{n, dot(n, a0)};
      Vec3 sigma[2];
      if (!cutPolygon(ctx.lightVertices, pi, touch, sigma[0], sigma[1])) continue;
      if (lengthSquared(sigma[1] - sigma[0]) == 0) continue;
      ++out.counts.candidates;
      bool haveBlockers = false;
      int genId = -1;
      ctx.receiverTree.nearPlane(pi, touch + ctx.cullPad, cut);
      for (int ri : cut) {
        const Receiver& rc = ctx.receivers[ri];
        Vec3 rho0, rho1;
        if (!cutPolygon(rc.front, pi, touch, rho0, rho1)) continue;
        const Vec3 rd = rho1 - rho0;
        const double rl2 = lengthSquared(rd);
        if (rl2 <= touch * touch) continue;
        Vec3 s0 = sigma[0], s1 = sigma[1], e[2][2] = {{a0, a1}, {b0, b1}};
        if (!clipSegment(s0, s1, rc.plane, touch)) continue;
        if (!clipSegment(e[0][0], e[0][1], rc.plane, touch) || !clipSegment(e[1][0], e[1][1], rc.plane, touch)) continue;
        // In-plane shadow of both edges from the light chord, as parameters along rho
        double lo = 0, hi = 1;
        inPlaneShadow(rc.plane, s0, s1, e, rho0, rd, rl2, touch, lo, hi);
        if (!(hi > lo)) continue;
        if (!haveBlockers) {
          ctx.blockersInPlane(pi, blockers);
          haveBlockers = true;
        }
        const std::array<std::array<Vec3, 2>, 2> through{{{e[0][0], e[0][1]}, {e[1][0], e[1][1]}}};
        const auto pieces = visibleAlongChord(ctx, rc, n, s0, s1, through, blockers, rho0, rd, lo, hi, -1);
        if (pieces.empty()) continue;
        if (genId < 0) {
          genId = static_cast<int>(out.generators.size());
          out.generators.push_back({DmEventType::kDegenerate, i, j, -2});
          out.counts.surfaces[static_cast<int>(DmEventType::kDegenerate)]++;
        }
        // Each piece's ends extended by the EEE chord tolerance (conservative: a dangling end splits
        // nothing): an end inside the chord is where the plane's lines start crossing an occluder, i.e.
        // where EEE surfaces meet the plane, whose polylines are placed only to that tolerance; short of
        // them, faces leaked round the end (stress seed 247: a pair of parallel bar edges and two EEE
        // curves ending on their plane within 1e-6 of each other)
        const double ext = tol::kEeeChord * ctx.scale / std::sqrt(rl2);
        for (const auto& [plo, phi] : pieces) {
          const double tlo = std::max(0.0, plo - ext), thi = std::min(1.0, phi + ext);
          out.traces[ri].push_back({rho0 + rd * tlo, rho0 + rd * thi, genId});
          out.counts.traces[static_cast<int>(DmEventType::kDegenerate)]++;
        }
      }
    }
  }
}

void traceCoplanarPairs(const LightContext& ctx, const std::vector<std::array<Vec3, 2>>& clipped,
                        const std::vector<bool>& usable, EventSet& result) {
  const int ne = static_cast<int>(ctx.edges.size());
  // In parallel over chunks of first edges, merged in order (deterministic)
  constexpr int kChunk = 8;
  const int chunks = (ne + kChunk - 1) / kChunk;
  std::vector<EventSet> parts(chunks);
  tbb::parallel_for(0, chunks, [&](int chunk) {
    traceCoplanarChunk(ctx, clipped, usable, chunk * kChunk, std::min(ne, (chunk + 1) * kChunk), parts[chunk]);
  });
  for (const EventSet& part : parts) mergeInto(result, part);
}

/// An occluder whose plane cuts the light (a wall through the light or under it, a box against it):
/// from a point of that plane the occluder is seen edge-on along the light's chord σ in the plane, and
/// the part of the light on the point's side is visible up to σ, so crossing the plane exchanges the
/// two parts (the oracle's loops bounded by the occluder's trace T on the light swap sides). The whole
/// plane is critical wherever a line in it from the receiver point reaches σ without crossing another
/// occluder (the occluder itself is edge-on). Generator: degenerate (polygon, −1, −5).
void traceOccluderPlanes(const LightContext& ctx, EventSet& out) {
  const double touch = ctx.touch;
  std::vector<Blocker> blockers;
  for (const Occluder& o : ctx.occluders) {
    const Plane pi{normalize(o.plane.n), dot(normalize(o.plane.n), o.vertices[0])};
    bool pos = false, neg = false;
    for (const Vec3& v : ctx.lightVertices) {
      pos = pos || pi.value(v) > touch;
      neg = neg || pi.value(v) < -touch;
    }
    if (!pos || !neg) continue;
    // Only an occluder reaching the light's plane is seen edge-on along its trace on the light (an
    // occluder below it is a pair of coplanar edges, traceCoplanarPairs)
    int onLight = 0;
    for (const Vec3& v : o.vertices) onLight += std::fabs(ctx.lightPlane.value(v)) <= touch;
    if (onLight < 2) continue;
    Vec3 sigma[2];
    if (!cutPolygon(ctx.lightVertices, pi, touch, sigma[0], sigma[1]) || lengthSquared(sigma[1] - sigma[0]) == 0) continue;
    ++out.counts.candidates;
    bool haveBlockers = false;
    int genId = -1;
    for (int ri = 0; ri < static_cast<int>(ctx.receivers.size()); ++ri) {
      const Receiver& rc = ctx.receivers[ri];
      if (rc.polygon == o.polygon) continue;
      Vec3 rho0, rho1;
      if (!cutPolygon(rc.front, pi, touch, rho0, rho1)) continue;
      const Vec3 rd = rho1 - rho0;
      if (lengthSquared(rd) <= touch * touch) continue;
      Vec3 s0 = sigma[0], s1 = sigma[1];
      if (!clipSegment(s0, s1, rc.plane, touch) || lengthSquared(s1 - s0) <= touch * touch) continue;
      if (!haveBlockers) {
        ctx.blockersInPlane(pi, blockers);
        haveBlockers = true;
      }
      const auto pieces = visibleAlongChord(ctx, rc, pi.n, s0, s1, {}, blockers, rho0, rd, 0, 1, o.polygon);
      for (const auto& [plo, phi] : pieces) {
        if (genId < 0) {
          genId = static_cast<int>(out.generators.size());
          out.generators.push_back({DmEventType::kDegenerate, o.polygon, -1, -5});
          out.counts.surfaces[static_cast<int>(DmEventType::kDegenerate)]++;
        }
        out.traces[ri].push_back({rho0 + rd * plo, rho0 + rd * phi, genId});
        out.counts.traces[static_cast<int>(DmEventType::kDegenerate)]++;
      }
    }
  }
}

/// Clips segment AB to convex sides (frontSides); false when nothing is left.
static bool clipToSides(Vec3& A, Vec3& B, const std::vector<Plane>& sides) {
  for (const Plane& side : sides)
    if (!clipSegment(A, B, side, 0.0)) return false;
  return true;
}

/// Adds trace AB on receiver `receiver` under one degenerate generator per receiver and kind (`tag`),
/// created on first use (genId −1 until then).
static void addDegenerateTrace(EventSet& out, int receiver, int& genId, int tag, const Vec3& A, const Vec3& B) {
  if (genId < 0) {
    genId = static_cast<int>(out.generators.size());
    out.generators.push_back({DmEventType::kDegenerate, -1, -1, tag});
    out.counts.surfaces[static_cast<int>(DmEventType::kDegenerate)]++;
  }
  out.traces[receiver].push_back({A, B, genId});
  out.counts.traces[static_cast<int>(DmEventType::kDegenerate)]++;
}

/// True when p (on the plane of convex polygon v, counter-clockwise about n) is inside it or within tol
/// of its boundary.
static bool pointInConvexPolygon(const Vec3& p, const std::vector<Vec3>& v, const Vec3& n, double tol) {
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % v.size()];
    const double l = length(b - a);
    if (l > 0 && dot(cross(b - a, p - a), n) < -tol * l) return false;
  }
  return true;
}

/// Receivers whose plane cuts or touches the light: S' has vertices h on the receiver's plane (a light
/// edge crossing it, or light vertices lying in it), and occluder features in the receiver's plane (vertices on it, edges piercing it at q) project
/// onto the horizon line from any receiver point. Their events are lines in the receiver's plane: from q
/// away from h, and through two such points q1, q2 when that line meets the horizon chord of S'; each
/// kept where the line is clear of the occluders' cuts with the receiver's plane (2D visibility).
void traceInPlane(const LightContext& ctx, EventSet& out) {
  const double touch = ctx.touch;
  for (int ri = 0; ri < static_cast<int>(ctx.receivers.size()); ++ri) {
    const Receiver& rc = ctx.receivers[ri];
    // S' vertices on the receiver's plane: where the light crosses it (S' is clipped exactly, by the
    // plane through the receiver's first vertex, as the oracle's), or light vertices lying in it (up to
    // kTouch: a vertex an ulp in front of the plane sees the receiver's chord edge-on, as one on it, and
    // its pencils cannot trace it)
    std::vector<Vec3> h;
    for (const Vec3& v : rc.sPrime) {
      const bool lightVertex = std::find(ctx.lightVertices.begin(), ctx.lightVertices.end(), v) != ctx.lightVertices.end();
      if (!lightVertex || std::fabs(rc.plane.value(v)) <= touch) h.push_back(v);
    }
    if (h.empty()) continue;
    std::vector<Vec3> q;
    for (const Edge& e : ctx.edges) {
      const Vec3 a = ctx.vertices[e.a], b = ctx.vertices[e.b];
      const double fa = rc.plane.value(a), fb = rc.plane.value(b);
      if ((fa > touch && fb < -touch) || (fa < -touch && fb > touch)) q.push_back(lerp(a, b, fa / (fa - fb)));
    }
    for (size_t v = 0; v < ctx.vertices.size(); ++v)
      if (std::fabs(rc.plane.value(ctx.vertices[v])) <= touch) q.push_back(ctx.vertices[v]);
    std::vector<Vec3> kept;
    for (const Vec3& p : q)
      if (ctx.lightPlane.value(p) > touch) kept.push_back(p);
    q.swap(kept);
    if (q.empty()) continue;
    const Vec3 hd = h.size() >= 2 ? h[1] - h[0] : Vec3{};
    // Vertices of the visible part of S' on the horizon that are no vertex of S': where an occluder
    // edge lying in the light's plane (a wall's top against the ceiling round a flush light) crosses the
    // receiver's plane inside the light, or ends on it there. Points of the receiver see S' cut by that
    // edge, so the cut's end on the horizon is a corner of what they see, and lines in the receiver's
    // plane from it through q are events as from h (stress seed 914: a box side facing a wall that
    // cuts the light, a tilted plate's edge sweeping past that corner, F 4.7 % of F_unoccluded high).
    for (int e : ctx.edgesInLightPlane) {
      const Vec3 a = ctx.vertices[ctx.edges[e].a], b = ctx.vertices[ctx.edges[e].b];
      const double fa = rc.plane.value(a), fb = rc.plane.value(b);
      Vec3 p;
      if ((fa > touch && fb < -touch) || (fa < -touch && fb > touch)) p = lerp(a, b, fa / (fa - fb));
      else if (std::fabs(fa) <= touch) p = a;
      else if (std::fabs(fb) <= touch) p = b;
      else continue;
      if (!pointInConvexPolygon(p, ctx.lightVertices, ctx.lightPlane.n, touch)) continue;
      bool known = false;
      for (size_t k = 0; k < h.size() && !known; ++k) known = lengthSquared(h[k] - p) <= touch * touch;
      if (!known) h.push_back(p);
    }
    // Occluders crossing the receiver's plane, as segments in it (2D visibility along the lines)
    std::vector<std::array<Vec3, 2>> cuts;
    for (const Occluder& o : ctx.occluders) {
      if (o.polygon == rc.polygon) continue;
      Vec3 A, B;
      bool crosses = false;
      if (!cutPolygon(o.vertices, rc.plane, touch, A, B, &crosses) || !crosses) continue;
      if (!clipSegment(A, B, ctx.lightPlane, touch)) continue;
      cuts.push_back({A, B});
    }
    // First crossing of the ray from `from` along dir with an occluder cut not passing through `from`
    auto firstCrossing = [&](const Vec3& from, const Vec3& dir) {
      double best = INFINITY;
      for (const auto& c : cuts) {
        if (distanceToLine(from, c[0], c[1]) <= touch) continue;
        const Vec3 e = c[1] - c[0];
        const double den = dot(cross(dir, e), rc.plane.n);
        if (std::fabs(den) <= tol::kDivisionFloor) continue;
        const double t = dot(cross(c[0] - from, e), rc.plane.n) / den;
        const double u = dot(cross(c[0] - from, dir), rc.plane.n) / den;
        if (t > 0 && u > tol::kEdgeInterior && u < 1 - tol::kEdgeInterior) best = std::min(best, t);
      }
      return best;
    };
    int genId = -1;
    auto emit = [&](const Vec3& from, const Vec3& dir) {
      // The line from the horizon point must be clear up to `from`; beyond it, clear up to the first cut
      const double limit = firstCrossing(from, dir);
      // The ray from `from` along dir, clipped to the receiver's front part (convex)
      double t0 = 0, t1 = limit;
      const auto& poly = rc.front;
      const Vec3 c = polygonCentroid(poly);
      for (size_t k = 0; k < poly.size(); ++k) {
        const Vec3 a = poly[k], b = poly[(k + 1) % poly.size()];
        Vec3 inward = cross(rc.plane.n, b - a);
        if (dot(inward, c - a) < 0) inward = -inward;
        const double f0 = dot(inward, from - a), fd = dot(inward, dir);
        if (fd == 0) {
          if (f0 < 0) return;
          continue;
        }
        const double t = -f0 / fd;
        if (fd > 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
      }
      if (!(t1 > t0) || !std::isfinite(t1)) return;
      addDegenerateTrace(out, ri, genId, -1, from + dir * t0, from + dir * t1);
    };
    auto clearBetween = [&](const Vec3& from, const Vec3& to) {
      // No occluder cut crosses the open segment (from, to) away from its ends
      const double l = length(to - from);
      return !(firstCrossing(to, (from - to) / l) < l - touch);
    };
    for (const Vec3& p : q)
      for (const Vec3& hv : h)
        if (lengthSquared(p - hv) > touch * touch && clearBetween(hv, p)) emit(p, normalize(p - hv));
    // Lines through two in-plane points that meet the horizon chord, beyond both points
    for (size_t i = 0; i < q.size() && h.size() >= 2; ++i)
      for (size_t j = i + 1; j < q.size(); ++j) {
        const Vec3 d = q[j] - q[i];
        if (length(d) <= touch) continue;
        // Crossing of line(q_i, q_j) with the horizon line, in the plane
        const Vec3 w = cross(d, hd);
        const double ww = dot(w, w);
        if (ww == 0) continue;
        const double s = dot(cross(h[0] - q[i], hd), w) / ww;  // along d from q_i
        const double u = dot(cross(h[0] - q[i], d), w) / ww;   // along hd from h0
        if (u < 0 || u > 1) continue;
        // Beyond both points, away from the horizon, clear from the horizon point to the farther one
        const Vec3 hp = h[0] + hd * u;
        if (s > 1 && clearBetween(hp, q[i])) emit(q[i], normalize(q[i] - q[j]));
        else if (s < 0 && clearBetween(hp, q[j])) emit(q[j], normalize(d));
      }
  }
}

/// Occluders piercing a receiver (interpenetrating or resting a hair off contact): the segment where the
/// occluder crosses the receiver's plane bounds the region under it, so it is a discontinuity (a contact
/// event without a shared edge). Conservative: no visibility test.
void traceReceiverCuts(const LightContext& ctx, EventSet& out) {
  const double touch = ctx.touch;
  for (int ri = 0; ri < static_cast<int>(ctx.receivers.size()); ++ri) {
    const Receiver& rc = ctx.receivers[ri];
    const std::vector<Plane> sides = frontSides(rc);
    int genId = -1;
    std::vector<int> near;  // the occluders that may cross the receiver's front part
    ctx.occluderTree.overlapping(polygonBox(rc.front), touch + ctx.cullPad, near);
    for (int oi : near) {
      const Occluder& o = ctx.occluders[oi];
      if (o.polygon == rc.polygon) continue;
      Vec3 A, B;
      bool crosses = false;
      if (!cutPolygon(o.vertices, rc.plane, touch, A, B, &crosses) || !crosses) continue;
      if (!clipToSides(A, B, sides) || lengthSquared(B - A) <= touch * touch) continue;
      addDegenerateTrace(out, ri, genId, -3, A, B);
    }
  }
}

/// Contact (D0) without visibility: every occluder edge lying in a receiver's plane bounds the region
/// the occluder rests on (dark on one side, possibly lit on the other from some part of the light even
/// where every line from a light vertex to it is blocked, so the VE traces miss it). Conservative: the
/// whole edge, clipped to the receiver's front part, no visibility test.
void traceContactEdges(const LightContext& ctx, EventSet& out) {
  const double touch = ctx.touch;
  for (int ri = 0; ri < static_cast<int>(ctx.receivers.size()); ++ri) {
    const Receiver& rc = ctx.receivers[ri];
    const std::vector<Plane> sides = frontSides(rc);
    int genId = -1;
    std::vector<int> near;  // the edges that may lie on the receiver's front part
    ctx.edgeTree.overlapping(polygonBox(rc.front), touch + ctx.cullPad, near);
    for (int e : near) {
      const Edge& edge = ctx.edges[e];
      Vec3 A = ctx.vertices[edge.a], B = ctx.vertices[edge.b];
      if (std::fabs(rc.plane.value(A)) > touch || std::fabs(rc.plane.value(B)) > touch) continue;
      bool other = false;
      for (int o : edge.occluders) other = other || ctx.occluders[o].polygon != rc.polygon;
      if (!other) continue;
      if (!clipToSides(A, B, sides) || lengthSquared(B - A) <= touch * touch) continue;
      addDegenerateTrace(out, ri, genId, -4, A, B);
    }
  }
}

}  // namespace dm

EventSet computeEvents(const Scene& scene, int light, const DmEventOptions& options) {
  dm::LightContext ctx(scene, light);
  if (!options.cull) ctx.disableCulling();
  return dm::computeEvents(ctx, options);
}

EventSet dm::computeEvents(const LightContext& ctx, const DmEventOptions& options) {
  using namespace dm;
  Timer timer;
  const int light = ctx.light;
  EventSet out;
  out.light = light;
  for (const Receiver& r : ctx.receivers) out.receivers.push_back(r.polygon);
  out.traces.resize(ctx.receivers.size());
  out.vertices = ctx.vertices;
  for (const Edge& e : ctx.edges) out.edges.push_back({e.a, e.b});

  const auto& L = ctx.lightVertices;
  const int nl = static_cast<int>(L.size());
  std::vector<Blocker> blockers;

  // Clipped occluder edges (the part in front of the light)
  std::vector<std::array<Vec3, 2>> clipped(ctx.edges.size());
  std::vector<bool> usable(ctx.edges.size(), false);
  for (size_t e = 0; e < ctx.edges.size(); ++e) {
    if (!ctx.edges[e].potential) continue;
    Vec3 a = ctx.vertices[ctx.edges[e].a], b = ctx.vertices[ctx.edges[e].b];
    if (!clipSegment(a, b, ctx.lightPlane, -ctx.touch)) continue;  // strictly in front somewhere
    if (!clipSegment(a, b, ctx.lightPlane, ctx.touch)) continue;
    clipped[e] = {a, b};
    usable[e] = true;
  }
  std::vector<bool> vertexUsable(ctx.vertices.size());
  for (size_t v = 0; v < ctx.vertices.size(); ++v)
    vertexUsable[v] = ctx.vertexPotential[v] && ctx.lightPlane.value(ctx.vertices[v]) > ctx.touch;
  // Occluder features lying in the light's plane, on the light: where an occluder crosses or touches the
  // light (a wall through it, a box against it, clipped to the light's front by LightContext), its cut
  // is an edge of the part of the light a receiver point can see, and the cut's end points on the light
  // are vertices of that part. They generate events as the light's own edges and vertices do: an edge
  // in the light's plane with an occluder vertex (non-source EV below, its light chord is the edge's
  // part on the light), a vertex on the light with an occluder edge (a pencil centred on the light, as
  // VE). The oracle names them by the occluder's trace on the light.
  auto onLightPlane = [&](const Vec3& p) { return std::fabs(ctx.lightPlane.value(p)) <= ctx.touch; };
  std::vector<bool> edgeOnLight(ctx.edges.size(), false);
  for (int e : ctx.edgesInLightPlane) {
    edgeOnLight[e] = true;
    clipped[e] = {ctx.vertices[ctx.edges[e].a], ctx.vertices[ctx.edges[e].b]};
  }
  std::vector<bool> vertexOnLight(ctx.vertices.size(), false);
  for (size_t v = 0; v < ctx.vertices.size(); ++v)
    vertexOnLight[v] = onLightPlane(ctx.vertices[v]) && pointInConvexPolygon(ctx.vertices[v], L, ctx.lightPlane.n, ctx.touch);

  // VE: light vertex + occluder edge
  for (int i = 0; i < nl; ++i)
    for (size_t e = 0; e < ctx.edges.size(); ++e) {
      if (!usable[e]) continue;
      ++out.counts.candidates;
      ctx.tracePencil(L[i], true, clipped[e][0], clipped[e][1], nullptr,
                      {DmEventType::kVE, i, static_cast<int>(e), -1}, out, blockers);
    }
  // EV: light edge + occluder vertex
  for (int i = 0; i < nl; ++i) {
    const Vec3 sigma[2] = {L[i], L[(i + 1) % nl]};
    for (size_t v = 0; v < ctx.vertices.size(); ++v) {
      if (!vertexUsable[v]) continue;
      ++out.counts.candidates;
      ctx.tracePencil(ctx.vertices[v], false, sigma[0], sigma[1], sigma,
                      {DmEventType::kEV, i, static_cast<int>(v), -1}, out, blockers);
    }
  }
  // A vertex of an occluder's cut on the light + occluder edge (lines from a point of the light)
  for (size_t v = 0; v < ctx.vertices.size(); ++v) {
    if (!vertexOnLight[v]) continue;
    for (size_t e = 0; e < ctx.edges.size(); ++e) {
      if (!usable[e] || static_cast<int>(v) == ctx.edges[e].a || static_cast<int>(v) == ctx.edges[e].b) continue;
      ++out.counts.candidates;
      ctx.tracePencil(ctx.vertices[v], true, clipped[e][0], clipped[e][1], nullptr,
                      {DmEventType::kEVNonSource, static_cast<int>(e), static_cast<int>(v), -1}, out, blockers);
    }
  }
  // The other vertices of the visible part of the light that lie on neither polygon's vertex: where an
  // occluder edge in the light's plane crosses a light edge or another such edge, inside the light.
  // Pencils centred there, with every occluder edge (generator degenerate (edge, −1, −6))
  {
    const Vec3& nL = ctx.lightPlane.n;
    std::vector<Vec3> centres;
    auto crossing = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
      const Vec3 ab = b - a, cd = d - c;
      const double den = dot(cross(ab, cd), nL);
      if (std::fabs(den) <= tol::kParallelSine * length(ab) * length(cd)) {
        // Parallel to rounding: whether they cross, and where, is decided exactly, as the oracle sees it
        // (stress seeds 792, 984, 997 rotated: a box touching the light along a light edge, its top edge
        // at a sine of 2.5e-16 to it, crossing it inside both at t = 0.18; the vertex of the visible part
        // there had no pencil). Both lie in the light's plane: dropped along its dominant axis.
        const AxisFrame frame = AxisFrame::unoriented(nL);
        const int i = frame.u, j = frame.v;
        const double exactDen = crossOfDifferences(a[i], a[j], b[i], b[j], c[i], c[j], d[i], d[j]);
        if (exactDen == 0) return;  // parallel: no single point
        const double t = crossOfDifferences(a[i], a[j], c[i], c[j], c[i], c[j], d[i], d[j]) / exactDen;
        const double u = crossOfDifferences(a[i], a[j], c[i], c[j], a[i], a[j], b[i], b[j]) / exactDen;
        if (t >= 0 && t <= 1 && u >= 0 && u <= 1) centres.push_back(a + ab * t);
        return;
      }
      const double t = dot(cross(c - a, cd), nL) / den, u = dot(cross(c - a, ab), nL) / den;
      const double slackT = ctx.touch / length(ab), slackU = ctx.touch / length(cd);
      if (t < -slackT || t > 1 + slackT || u < -slackU || u > 1 + slackU) return;
      centres.push_back(a + ab * std::clamp(t, 0.0, 1.0));
    };
    std::vector<int> onLight;
    for (size_t e = 0; e < ctx.edges.size(); ++e)
      if (edgeOnLight[e]) onLight.push_back(static_cast<int>(e));
    for (size_t i = 0; i < onLight.size(); ++i) {
      const Vec3 a = clipped[onLight[i]][0], b = clipped[onLight[i]][1];
      for (int k = 0; k < nl; ++k) crossing(a, b, L[k], L[(k + 1) % nl]);
      for (size_t j = i + 1; j < onLight.size(); ++j) {
        const Vec3 c = clipped[onLight[j]][0], d = clipped[onLight[j]][1];
        const size_t before = centres.size();
        crossing(a, b, c, d);
        if (centres.size() > before && !pointInConvexPolygon(centres.back(), L, nL, ctx.touch)) centres.pop_back();
      }
    }
    for (const Vec3& c : centres)
      for (size_t e = 0; e < ctx.edges.size(); ++e) {
        if (!usable[e]) continue;
        ++out.counts.candidates;
        ctx.tracePencil(c, true, clipped[e][0], clipped[e][1], nullptr, {DmEventType::kDegenerate, static_cast<int>(e), -1, -6},
                        out, blockers);
      }
  }
  // A pencil centred at c (an occluder vertex, or the crossing of two edges) over the usable or on-light
  // occluder edge e: the lines through c and e that stab the light, in their plane where it cuts the light
  // (non-source EV). A plane needs |(g0 − c) × (g1 − c)| above minNormal (c off the edge's line).
  auto edgePencil = [&](const Vec3& c, size_t e, double minNormal, DmGenerator gen) {
    const Vec3 g0 = clipped[e][0], g1 = clipped[e][1];
    const Vec3 normal = cross(g0 - c, g1 - c);
    const double len = length(normal);
    if (!(len > minNormal)) return;
    const Plane pi{normal / len, dot(normal / len, c)};
    Vec3 sigma[2];
    if (!cutPolygon(L, pi, ctx.touch, sigma[0], sigma[1])) return;
    if (lengthSquared(sigma[1] - sigma[0]) == 0) return;
    ++out.counts.candidates;
    ctx.tracePencil(c, false, g0, g1, sigma, gen, out, blockers);
  };
  // Two occluder edges crossing in 3D, inside both (a box's top edge across the side edge of a panel in
  // the same plane, two furniture edges meeting): the crossing is a vertex of the occluders' union as
  // every point of the light sees it, though of neither polygon, so it generates the events a vertex
  // does: with each light edge (EV) and with every other occluder edge (non-source EV). They are the EEE
  // surfaces of the two edges and a third, which degenerate into the pencil through the crossing
  // (their other part, the plane of the two edges, is traceCoplanarPairs'). Generator degenerate
  // (edge, edge, −7) for the EV pencils, and (edge of the pencil, −1, −7) for the non-source ones.
  {
    struct Crossing {
      Vec3 x;
      int e1, e2;
    };
    std::vector<Crossing> crossings;
    std::vector<Bounds3> boxes(ctx.edges.size());
    std::vector<int> order;
    for (size_t e = 0; e < ctx.edges.size(); ++e) {
      if (!usable[e]) continue;
      boxes[e].extend(clipped[e][0]);
      boxes[e].extend(clipped[e][1]);
      order.push_back(static_cast<int>(e));
    }
    std::sort(order.begin(), order.end(), [&](int p, int q) { return boxes[p].lo.x < boxes[q].lo.x; });
    for (size_t i = 0; i < order.size(); ++i) {
      const int e1 = order[i];
      const Vec3 a = clipped[e1][0], ab = clipped[e1][1] - a;
      for (size_t j = i + 1; j < order.size() && boxes[order[j]].lo.x <= boxes[e1].hi.x + ctx.touch; ++j) {
        const int e2 = order[j];
        const Edge& E1 = ctx.edges[e1];
        const Edge& E2 = ctx.edges[e2];
        if (E1.a == E2.a || E1.a == E2.b || E1.b == E2.a || E1.b == E2.b) continue;  // sharing a vertex
        bool overlap = true;
        for (int k = 1; k < 3; ++k)
          overlap = overlap && boxes[e2].lo[k] <= boxes[e1].hi[k] + ctx.touch && boxes[e2].hi[k] >= boxes[e1].lo[k] - ctx.touch;
        if (!overlap) continue;
        const Vec3 c = clipped[e2][0], cd = clipped[e2][1] - c;
        const Vec3 n = cross(ab, cd);
        const double nn = length(n);
        if (nn <= ctx.touch * std::max(length(ab), length(cd))) continue;  // parallel (coplanar pairs')
        if (std::fabs(dot(n / nn, c - a)) > ctx.touch) continue;            // skew: no crossing
        const double t = dot(cross(c - a, cd), n) / (nn * nn), u = dot(cross(c - a, ab), n) / (nn * nn);
        // Inside both, away from their ends (an end on the other edge is a vertex already)
        const double slackT = ctx.touch / length(ab), slackU = ctx.touch / length(cd);
        if (!(t > slackT && t < 1 - slackT && u > slackU && u < 1 - slackU)) continue;
        const Vec3 x = a + ab * t;
        if (!(ctx.lightPlane.value(x) > ctx.touch)) continue;  // on the light: the −6 centres
        crossings.push_back({x, e1, e2});
      }
    }
    for (const Crossing& cr : crossings) {
      for (int i = 0; i < nl; ++i) {
        const Vec3 sigma[2] = {L[i], L[(i + 1) % nl]};
        ++out.counts.candidates;
        ctx.tracePencil(cr.x, false, sigma[0], sigma[1], sigma, {DmEventType::kDegenerate, cr.e1, cr.e2, -7}, out, blockers);
      }
      for (size_t e = 0; e < ctx.edges.size(); ++e) {
        if ((!usable[e] && !edgeOnLight[e]) || static_cast<int>(e) == cr.e1 || static_cast<int>(e) == cr.e2) continue;
        // not when the crossing is on the edge's line
        edgePencil(cr.x, e, ctx.touch * length(clipped[e][1] - clipped[e][0]),
                   {DmEventType::kDegenerate, static_cast<int>(e), -1, -7});
      }
    }
  }
  // Non-source EV: occluder edge + occluder vertex, lines through the vertex and the edge stabbing the light
  std::vector<int> wedge;  // the vertices whose plane with the edge may cut the light
  for (size_t e = 0; e < ctx.edges.size(); ++e) {
    if (!usable[e] && !edgeOnLight[e]) continue;
    ctx.vertexTree.inLineWedge(clipped[e][0], clipped[e][1] - clipped[e][0], L, ctx.touch + ctx.cullPad,
                               ctx.cullPad * ctx.scale, wedge);
    for (int vi : wedge) {
      const size_t v = static_cast<size_t>(vi);
      if (!vertexUsable[v] || static_cast<int>(v) == ctx.edges[e].a || static_cast<int>(v) == ctx.edges[e].b) continue;
      edgePencil(ctx.vertices[v], e, 0, {DmEventType::kEVNonSource, static_cast<int>(e), static_cast<int>(v), -1});
    }
  }
  // Two edges at a vertex projecting onto one line (the point crosses the plane of a face, which turns
  // edge-on): the lines through the vertex in the plane of the two edges that stab the light
  for (size_t v = 0; v < ctx.vertices.size(); ++v) {
    if (!vertexUsable[v]) continue;
    const auto& inc = ctx.vertexEdges[v];
    const Vec3& c = ctx.vertices[v];
    for (size_t i = 0; i < inc.size(); ++i)
      for (size_t j = i + 1; j < inc.size(); ++j) {
        const Edge& e1 = ctx.edges[inc[i]];
        const Edge& e2 = ctx.edges[inc[j]];
        if (!e1.potential && !e2.potential) continue;
        const Vec3 o1 = ctx.vertices[e1.a == static_cast<int>(v) ? e1.b : e1.a];
        const Vec3 o2 = ctx.vertices[e2.a == static_cast<int>(v) ? e2.b : e2.a];
        Vec3 normal = cross(o1 - c, o2 - c);
        const double len = length(normal);
        if (len <= ctx.touch * std::max(length(o1 - c), length(o2 - c))) continue;  // collinear edges
        const Plane pi{normal / len, dot(normal / len, c)};
        Vec3 sigma[2];
        if (!cutPolygon(L, pi, ctx.touch, sigma[0], sigma[1])) continue;
        if (lengthSquared(sigma[1] - sigma[0]) == 0) continue;
        ++out.counts.candidates;
        ctx.tracePencil(c, false, sigma[0], sigma[1], sigma,
                        {DmEventType::kEVNonSource, inc[i], static_cast<int>(v), inc[j]}, out, blockers);
      }
  }
  out.counts.secondsPencils = timer.seconds();
  timer.reset();
  {
    // An edge lying on the light (a wall's top through it) pairs with the occluder edges parallel to it as
    // a light edge would: lines meeting both lie in their plane (stress seed 122: a wall's top edge on the
    // light and a box's top edge parallel to it)
    std::vector<bool> pairable(usable);
    for (size_t e = 0; e < pairable.size(); ++e) pairable[e] = pairable[e] || edgeOnLight[e];
    traceCoplanarPairs(ctx, clipped, pairable, out);
  }
  out.counts.secondsCoplanar = timer.seconds();
  timer.reset();
  traceInPlane(ctx, out);
  traceOccluderPlanes(ctx, out);
  traceReceiverCuts(ctx, out);
  traceContactEdges(ctx, out);
  out.counts.secondsInPlane = timer.seconds();
  timer.reset();
  // EEE seeds at piercing points: where an occluder edge e crosses a receiver's plane inside it (a
  // panel standing through a box top, noisy contacts), the lines from a light edge σ through that point
  // q meeting another edge e2 end an EEE surface (σ, e, e2) on the receiver, at q. No pencil need pass
  // there unobstructed to tag it (stress seed 74: a box top piercing the panel below it, a light box's
  // edge, the light edge: the surface's only lines reach the panel between its bottom and q). Tags only:
  // the EEE tracer decides validity.
  if (options.eee) {
    // Occluder edges a hair in front of the light and beside it, within kGrazeDistance × diagonal (a
    // ceiling panel's edge along a flush light's edge, with noise): where the panel's projection covers
    // the light's edge, such an edge bounds the part of the light a point sees as that light edge does,
    // and the lines from a piercing point through it start EEE surfaces as the light edges' do (stress
    // seed 584: a panel edge 1.6e-7 below the light and 7.6e-8 beside it, a box edge piercing the floor).
    std::vector<int> nearLight;
    {
      const double g = tol::kGrazeDistance * ctx.scale;
      Bounds3 lightBox;
      for (const Vec3& v : ctx.lightVertices) lightBox.extend(v);
      for (size_t e = 0; e < ctx.edges.size(); ++e) {
        if (!usable[e] || !ctx.edges[e].potential) continue;
        const Vec3 a = clipped[e][0], b = clipped[e][1];
        if (!(std::fabs(ctx.lightPlane.value(a)) <= g && std::fabs(ctx.lightPlane.value(b)) <= g)) continue;
        bool overlap = true;
        for (int k = 0; k < 3; ++k)
          overlap = overlap && std::min(a[k], b[k]) <= lightBox.hi[k] + g && std::max(a[k], b[k]) >= lightBox.lo[k] - g;
        if (overlap) nearLight.push_back(static_cast<int>(e));
      }
    }
    // The lines from a point q of occluder edge e through another edge e2 that reach a light edge σ (or
    // an edge in nearLight, beyond e2) are lines of the surface (σ, e, e2): tag it, seeded with that line.
    // The crossings c of the usable edges e2 (other than e and `other`) with the plane through q and the
    // segment [A, B]: fn(e2, c, the plane).
    std::vector<int> crossing;  // the edges that may cross forCrossings' plane
    auto forCrossings = [&](const Vec3& q, const Vec3& A, const Vec3& B, size_t e, int other, const auto& fn) {
      const Vec3 normal = cross(A - q, B - q);
      const double len = length(normal);
      if (!(len > 0)) return;
      const Plane pi{normal / len, dot(normal / len, q)};
      ctx.edgeTree.nearPlane(pi, ctx.touch + ctx.cullPad, crossing);
      for (int e2i : crossing) {
        const size_t e2 = static_cast<size_t>(e2i);
        if (e2 == e || static_cast<int>(e2) == other || !usable[e2] || !ctx.edges[e2].potential) continue;
        const Vec3 c0 = clipped[e2][0], c1 = clipped[e2][1];
        const double g0 = pi.value(c0), g1 = pi.value(c1);
        if (!((g0 > ctx.touch && g1 < -ctx.touch) || (g0 < -ctx.touch && g1 > ctx.touch))) continue;
        fn(e2, lerp(c0, c1, g0 / (g0 - g1)), pi);
      }
    };
    auto tagTriple = [&](int x, int y, int z, const Vec3& q, const Vec3& dir) {
      std::array<int, 3> tr{x, y, z};
      std::sort(tr.begin(), tr.end());
      auto& seeds = ctx.eeeTags[tr];
      if (seeds.size() < LightContext::kMaxSeeds) seeds.push_back({q, dir});
    };
    // The lines from a point q of occluder edge e through another edge e2 that reach a light edge σ (or
    // an edge in nearLight, beyond e2) are lines of the surface (σ, e, e2): tag it, seeded with that line.
    auto seedThrough = [&](const Vec3& q, size_t e) {
      for (int i = 0; i < nl; ++i) {
        const Vec3 s0 = ctx.lightVertices[i], s1 = ctx.lightVertices[(i + 1) % nl];
        forCrossings(q, s0, s1, e, -1, [&](size_t e2, const Vec3& c, const Plane&) {
          // The line from q through c reaches the light's plane on the segment σ, c between them
          const double hq = ctx.lightPlane.value(q), hc = ctx.lightPlane.value(c);
          if (!(hc > 0 && hc < hq)) return;
          const Vec3 l = q + (c - q) * (hq / (hq - hc));
          const Vec3 sd = s1 - s0;
          const double t = dot(l - s0, sd) / dot(sd, sd);
          if (t < 0 || t > 1) return;
          tagTriple(-1 - i, static_cast<int>(e), static_cast<int>(e2), q, c - q);
        });
      }
      // The same through two occluder edges e2 and en, en beyond e2: for an edge in nearLight the line
      // then reaches the light's edge region (it bounds what a point sees as a light edge does); for any
      // other usable edge, the line must go on to stab the light (stress seed 986: a box's vertical edge
      // piercing the floor, the box top's edge at its corner 4e-5 × diagonal away, a wall's top 1.4e-5 ×
      // diagonal below the light: the surface of the three lit a strip of floor and was never traced)
      auto throughEdge = [&](int en, bool atLight) {
        if (en == static_cast<int>(e)) return;
        const Vec3 A = clipped[en][0], B = clipped[en][1];
        forCrossings(q, A, B, e, en, [&](size_t e2, const Vec3& c, const Plane& pi) {
          const double hq = ctx.lightPlane.value(q), hc = ctx.lightPlane.value(c);
          if (!(hc < hq)) return;
          // The line from q through c meets the edge beyond c (t > 1), inside it
          const Vec3 dir = c - q, ab = B - A;
          const double den = dot(cross(dir, ab), pi.n);
          if (den == 0) return;
          const double t = dot(cross(A - q, ab), pi.n) / den, sa = dot(cross(A - q, dir), pi.n) / den;
          if (!(t > 1 && sa >= 0 && sa <= 1)) return;
          if (!atLight) {
            if (!(hc > 0)) return;
            const double s = hq / (hq - hc);  // the light's plane at q + s·dir
            if (!(t < s)) return;              // en between c and the light
            const Vec3 l = q + dir * s;
            if (!pointInConvexPolygon(l, ctx.lightVertices, ctx.lightPlane.n, ctx.touch)) return;
          }
          tagTriple(en, static_cast<int>(e), static_cast<int>(e2), q, dir);
        });
      };
      for (int en : nearLight) throughEdge(en, true);
      for (size_t en = 0; en < ctx.edges.size(); ++en)
        if (usable[en] && ctx.edges[en].potential && !std::binary_search(nearLight.begin(), nearLight.end(), static_cast<int>(en)))
          throughEdge(static_cast<int>(en), false);
    };
    std::vector<int> near;  // the edges that may pierce the receiver inside it (to touch)
    for (const Receiver& rc : ctx.receivers) {
      const std::vector<Plane> sides = frontSides(rc);
      auto inside = [&](const Vec3& q) {
        for (const Plane& side : sides)
          if (!(side.value(q) >= -ctx.touch)) return false;
        return ctx.lightPlane.value(q) > ctx.touch;
      };
      ctx.edgeTree.overlapping(grownPolygonBox(rc.front, rc.plane, ctx.touch), ctx.cullPad, near);
      for (int ei : near) {
        const size_t e = static_cast<size_t>(ei);
        if (!usable[e] || !ctx.edges[e].potential) continue;
        const Vec3 a = clipped[e][0], b = clipped[e][1];
        const double fa = rc.plane.value(a), fb = rc.plane.value(b);
        if ((fa > ctx.touch && fb < -ctx.touch) || (fa < -ctx.touch && fb > ctx.touch)) {
          const Vec3 q = lerp(a, b, fa / (fa - fb));
          if (inside(q)) seedThrough(q, e);
        }
      }
    }
  }
  out.eeeChord = tol::kEeeChord * ctx.scale;
  if (options.eee) traceEeeEvents(ctx, out);
  out.counts.secondsEee = timer.seconds();
  return out;
}

}  // namespace penumbra
