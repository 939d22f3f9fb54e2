#include "dm/eee.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <tbb/parallel_for.h>

#include "geometry/tolerances.h"

namespace penumbra::dm {

namespace {

/// The real roots in [0, 1] of c[0] + c[1] u + c[2] u² + c[3] u³, each to within a few ulps: the
/// interval is split at the roots of the derivative into monotone pieces, and each piece with a sign
/// change is bisected. A polynomial that is zero to rounding everywhere (a fourth line in the surface's
/// regulus) has no isolated root and gives none.
std::vector<double> cubicRootsInUnit(const double c[4]) {
  std::vector<double> roots;
  const double scale = std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]) + std::fabs(c[3]);
  if (!(scale > 0) || !std::isfinite(scale)) return roots;
  const auto f = [&](double u) { return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]; };
  std::vector<double> cuts{0.0};
  // f' = c1 + 2 c2 u + 3 c3 u²
  const double qa = 3 * c[3], qb = 2 * c[2], qc = c[1];
  if (qa != 0) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (qb + std::copysign(sq, qb));
      for (double r : {q / qa, q != 0 ? qc / q : NAN})
        if (r > 0 && r < 1) cuts.push_back(r);
    }
  } else if (qb != 0) {
    const double r = -qc / qb;
    if (r > 0 && r < 1) cuts.push_back(r);
  }
  cuts.push_back(1.0);
  std::sort(cuts.begin(), cuts.end());
  const double zero = tol::kCubicZero * scale;  // rounding of the coefficients' evaluation
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    double lo = cuts[i], hi = cuts[i + 1];
    double flo = f(lo), fhi = f(hi);
    if (std::fabs(flo) <= zero && std::fabs(fhi) <= zero) continue;  // flat: no isolated root
    if (std::fabs(flo) <= zero) {
      roots.push_back(lo);
      continue;
    }
    if (std::fabs(fhi) <= zero) {
      roots.push_back(hi);
      continue;
    }
    if ((flo < 0) == (fhi < 0)) continue;
    // Newton's method kept inside the bracket (a bisection step whenever it would leave it or stall)
    double u = lo - flo * (hi - lo) / (fhi - flo);
    for (int it = 0; it < 100; ++it) {
      const double fu = f(u);
      if (fu == 0) break;
      ((fu < 0) == (flo < 0) ? lo : hi) = u;
      if (!(hi - lo > tol::kParameterUlps * std::max(1.0, std::fabs(u)))) break;
      const double df = (3 * c[3] * u + 2 * c[2]) * u + c[1];
      double next = df != 0 ? u - fu / df : NAN;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (next == u) break;
      u = next;
    }
    roots.push_back(u);
  }
  return roots;
}

/// The state of one line of an EEE surface.
struct LineState {
  bool valid = false;
  int blocker = -1;   ///< when not valid: the occluder obstructing the line, if that is why
  int reason = 0;     ///< diagnostics: why not valid (kReasonNames)
  Vec3 l, w;          ///< the line (light point, unit direction), when it exists
  int receiver = -1;  ///< index into LightContext::receivers
  Vec3 p;             ///< the line's point on the receiver
  bool operator==(const LineState& o) const { return valid == o.valid && receiver == o.receiver; }
  /// Invalid lines told apart by what stops them once they are on the surface's three segments and on
  /// the light (obstructed by a polygon, reaching nothing, reaching a polygon that does not receive):
  /// between two such lines a run of valid lines may be hidden, where the line passes the edge of one
  /// polygon and reaches a receiver before another (stress seed 270: lines obstructed by a shelf, then
  /// passing over the receiver's top, with a strip of the receiver above the shelf between them).
  bool sameOutcome(const LineState& o) const {
    if (!(*this == o)) return false;
    if (valid) return true;
    const bool stopped = reason >= 7, otherStopped = o.reason >= 7;
    if (stopped != otherStopped) return false;
    return !stopped || (reason == o.reason && blocker == o.blocker);
  }
};

struct Segment3 {
  Vec3 a, b;
};

class EeeSurface {
 public:
  EeeSurface(const LightContext& ctx, const std::array<int, 3>& triple) : m_ctx(ctx) {
    // The parameter edge: the light edge if there is one (triples are sorted, light edges negative)
    for (int k = 0; k < 3; ++k) {
      const int e = triple[k];
      Segment3 s;
      if (e < 0) {
        const int i = -1 - e;
        const auto& L = ctx.lightVertices;
        s = {L[i], L[(i + 1) % L.size()]};
        m_lightEdge = true;
      } else {
        s = {ctx.vertices[ctx.edges[e].a], ctx.vertices[ctx.edges[e].b]};
        Vec3 a = s.a, b = s.b;
        clipSegment(a, b, ctx.lightPlane, ctx.eeeTouch);
        s = {a, b};
      }
      m_edges[k] = s;
    }
    // Two generators whose lines meet (to eeeTouch) at an end of one of them, within the other: an edge
    // ending on another (a box corner on a box's edge). Every line of the surface passes through that
    // point, where it meets the edge ending there at s = 0 or 1 exactly, so the rounding of s would make
    // the lines valid or not at random along a run (stress seed 376 snapped: the curve broken into 20
    // pieces, the face beyond a gap unsplit). That edge's ends are judged within eeeTouch, as the
    // blockers are.
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        const Vec3 di = m_edges[i].b - m_edges[i].a, dj = m_edges[j].b - m_edges[j].a;
        const Vec3 n = cross(di, dj);
        const double nn = dot(n, n);
        if (!(nn > 0)) continue;
        const Vec3 r = m_edges[j].a - m_edges[i].a;
        const double ti = dot(cross(r, dj), n) / nn, tj = dot(cross(r, di), n) / nn;
        const Vec3 qi = m_edges[i].a + di * ti, qj = m_edges[j].a + dj * tj;
        if (length(qi - qj) > ctx.eeeTouch) continue;
        const double li = length(di), lj = length(dj);
        const double si = ctx.eeeTouch / li, sj = ctx.eeeTouch / lj;
        if (ti < -si || ti > 1 + si || tj < -sj || tj > 1 + sj) continue;
        const auto atEnd = [](double t, double slack) { return std::fabs(t) <= slack || std::fabs(t - 1) <= slack; };
        if (atEnd(ti, si)) m_endSlack[i] = si;
        if (atEnd(tj, sj)) m_endSlack[j] = sj;
      }
  }

  bool lightEdge() const { return m_lightEdge; }

  /// The parameter u of the point of the parameter edge closest to the line (p, d).
  double parameterOf(const Vec3& p, const Vec3& d) const {
    const Vec3 e = m_edges[0].b - m_edges[0].a;
    const Vec3 n = cross(e, d);
    const double nn = dot(n, n);
    if (!(nn > 0)) return NAN;
    return dot(cross(p - m_edges[0].a, d), n) / nn;
  }

  /// The parameters in [0, 1] where a line of the surface may change its state: where it meets a fourth
  /// edge (of an occluder, a receiver or the light) within that edge, or passes an end of one of the two
  /// other generator segments, or its light point crosses a receiver's plane. Between two consecutive ones
  /// the first polygon the line reaches, and whether it is obstructed, stay the same, so one sample on each
  /// side of each of them finds every run of valid lines, however narrow (a strip of a receiver between
  /// a shelf piercing it and its top, 3e-7 of u wide: stress seed 270). A line X(u) + t w(u) meets the line
  /// (a, d) where det[X − a, w, d] = 0; X is linear in u and w = n1 × n2 quadratic, so that is a cubic
  /// (the lines meeting four lines are two, the third root is where w vanishes).
  std::vector<double> criticalParameters() const {
    std::vector<double> out;
    const Vec3 X0 = m_edges[0].a, Dx = m_edges[0].b - m_edges[0].a;
    auto meets = [&](const Vec3& a, const Vec3& d, bool segment) {
      for (double u : meetingLine(a, d, segment)) out.push_back(u);
    };
    const auto isGenerator = [&](const Vec3& a, const Vec3& b) {
      for (const Segment3& g : m_edges)
        if ((g.a == a && g.b == b) || (g.a == b && g.b == a)) return true;
      return false;
    };
    for (const Occluder& o : m_ctx.occluders)
      for (size_t i = 0; i < o.vertices.size(); ++i) {
        const Vec3 a = o.vertices[i], b = o.vertices[(i + 1) % o.vertices.size()];
        if (!isGenerator(a, b)) meets(a, b - a, true);
      }
    const auto& L = m_ctx.lightVertices;
    for (size_t i = 0; i < L.size(); ++i)
      if (!isGenerator(L[i], L[(i + 1) % L.size()])) meets(L[i], L[(i + 1) % L.size()] - L[i], true);
    for (const Receiver& r : m_ctx.receivers) {  // the light point crossing the receiver's plane
      const Vec3 d = cross(r.plane.n, m_ctx.lightPlane.n);
      const double dd = dot(d, d);
      if (!(dd > 0)) continue;
      const Vec3 a = cross(r.plane.n * m_ctx.lightPlane.d - m_ctx.lightPlane.n * r.plane.d, d) / dd;
      meets(a, d, false);
    }
    // The line through an end P of generator k meeting the other generator's line: X(u) in the plane of P
    // and that line
    for (int k = 1; k < 3; ++k)
      for (const Vec3& P : {m_edges[k].a, m_edges[k].b}) {
        const Segment3& other = m_edges[3 - k];
        const Vec3 N = cross(other.a - P, other.b - other.a);
        const double den = dot(Dx, N);
        if (den == 0) continue;
        const double u = -dot(X0 - P, N) / den;
        if (u >= 0 && u <= 1) out.push_back(u);
      }
    return out;
  }

  /// The parameters u in [0, 1] where the surface's line meets the line (a, d) (with `segment`: within
  /// a + [0, 1] d, to kSampleMargin). X(u) + t w(u) meets (a, d) where det[X − a, w, d] = 0; X is linear
  /// in u and w = na × nb quadratic (na(u) = da × (a1 − X(u)), likewise nb), so that is a cubic.
  std::vector<double> meetingLine(const Vec3& a, const Vec3& d, bool segment) const {
    std::vector<double> out;
    const Vec3 X0 = m_edges[0].a, Dx = m_edges[0].b - m_edges[0].a;
    const Vec3 da = m_edges[1].b - m_edges[1].a, db = m_edges[2].b - m_edges[2].a;
    const Vec3 A0 = cross(da, m_edges[1].a - X0), A1 = -cross(da, Dx);
    const Vec3 B0 = cross(db, m_edges[2].a - X0), B1 = -cross(db, Dx);
    const Vec3 W0 = cross(A0, B0), W1 = cross(A0, B1) + cross(A1, B0), W2 = cross(A1, B1);
    const Vec3 C0 = cross(W0, d), C1 = cross(W1, d), C2 = cross(W2, d);
    const Vec3 P0 = X0 - a;
    const double c[4] = {dot(P0, C0), dot(P0, C1) + dot(Dx, C0), dot(P0, C2) + dot(Dx, C1), dot(Dx, C2)};
    for (double u : cubicRootsInUnit(c)) {
      if (segment) {
        const Vec3 X = X0 + Dx * u, w = W0 + W1 * u + W2 * (u * u);
        const Vec3 cw = cross(d, w);
        const double cc = dot(cw, cw);
        if (!(cc > 0)) continue;
        const double s = dot(cross(X - a, w), cw) / cc;
        if (s < -tol::kSampleMargin || s > 1 + tol::kSampleMargin) continue;  // a sample too many is harmless
      }
      out.push_back(u);
    }
    return out;
  }

  /// The surface's line at u (its point l on the light's plane, unit direction w away from the light),
  /// whatever its validity; false where it does not exist (the generators' planes parallel, or the line
  /// parallel to the light).
  bool lineAt(double u, Vec3& l, Vec3& w) const {
    const Vec3 X = lerp(m_edges[0].a, m_edges[0].b, u);
    const Vec3 da = m_edges[1].b - m_edges[1].a, db = m_edges[2].b - m_edges[2].a;
    w = cross(cross(da, m_edges[1].a - X), cross(db, m_edges[2].a - X));
    const double wl = length(w);
    if (!(wl > 0)) return false;
    w = w / wl;
    if (dot(w, m_ctx.lightPlane.n) < 0) w = -w;
    const double wn = dot(w, m_ctx.lightPlane.n);
    if (wn <= tol::kParallelSine) return false;
    l = X + w * (-m_ctx.lightPlane.value(X) / wn);
    return true;
  }

  /// The line through the parameter edge's point at u meeting the other two edges' lines.
  LineState at(double u) const {
    LineState st;
    const Vec3 X = lerp(m_edges[0].a, m_edges[0].b, u);
    const Vec3 da = m_edges[1].b - m_edges[1].a, db = m_edges[2].b - m_edges[2].a;
    const Vec3 na = cross(da, m_edges[1].a - X), nb = cross(db, m_edges[2].a - X);
    Vec3 w = cross(na, nb);
    const double wl = length(w);
    st.reason = 1;
    if (!(wl > 0)) return st;
    w = w / wl;
    if (dot(w, m_ctx.lightPlane.n) < 0) w = -w;
    const double wn = dot(w, m_ctx.lightPlane.n);
    st.reason = 2;
    if (wn <= tol::kParallelSine) return st;  // parallel to the light
    // The points on the other two edges (within the segments)
    double lambda[3];
    lambda[0] = 0;
    for (int k = 1; k < 3; ++k) {
      const Vec3 d = m_edges[k].b - m_edges[k].a;
      const Vec3 c = cross(d, w);
      const double cc = dot(c, c);
      st.reason = 2 + k;
      if (cc == 0) return st;
      const double s = dot(cross(X - m_edges[k].a, w), c) / cc;
      if (s < -m_endSlack[k] || s > 1 + m_endSlack[k]) return st;
      lambda[k] = dot(m_edges[k].a + d * s - X, w);
    }
    // The light point: on the light polygon, before every generator
    const double lx = -m_ctx.lightPlane.value(X) / wn;  // X + lx w on the light's plane
    const Vec3 l = X + w * lx;
    st.l = l;
    st.w = w;
    st.reason = 5;
    if (!insideLight(l)) return st;
    double far = 0;
    for (double lam : lambda) far = std::max(far, lam - lx);
    st.reason = 6;
    for (double lam : lambda)
      if (lam - lx < -m_ctx.eeeTouch) return st;
    st.reason = 7;
    // Unobstructed from the light to the last generator; the first polygon beyond it receives
    double hitT = INFINITY;
    int hitOcc = -1;
    thread_local std::vector<std::pair<double, int>> hits;  // (t, occluder) of hits beyond the generators
    hits.clear();
    // Only the occluders whose inside test can pass somewhere along the line beyond the light point
    thread_local std::vector<int> along;
    m_ctx.occluderHitTree.alongLine(l, w, m_ctx.eeeTouch - m_ctx.cullPad, INFINITY, m_ctx.cullPad, along);
    for (int o : along) {
      const Occluder& oc = m_ctx.occluders[o];
      const double den = dot(oc.plane.n, w);
      if (std::fabs(den) < tol::kLinePlaneParallel) continue;
      const double t = (oc.plane.d - dot(oc.plane.n, l)) / den;
      if (t <= m_ctx.eeeTouch) continue;
      if (t > far + m_ctx.eeeTouch && t > hitT + m_ctx.eeeTouch) continue;  // neither obstructing nor nearest
      const Vec3 q = l + w * t;
      const double inside = insideMargin(oc, q);
      if (inside < -m_ctx.eeeTouch) continue;
      if (t < far - m_ctx.eeeTouch) {
        // Touching a generator edge is not an obstruction
        if (nearGenerator(q) || inside <= m_ctx.eeeTouch) continue;
        st.blocker = o;
        return st;
      }
      if (t <= far + m_ctx.eeeTouch && nearGenerator(q)) continue;
      if (t < hitT + m_ctx.eeeTouch) hits.push_back({t, o});
      if (t < hitT) hitT = t, hitOcc = o;
    }
    st.reason = 8;
    if (hitOcc < 0) return st;
    st.reason = 9;
    st.blocker = hitOcc;  // (the receiver: a change of receiver is a line grazing one of its edges)
    // Polygons hit at the same point (to eeeTouch) lie in one plane there: a table leg's top flush with
    // the table's underside. The one facing the light receives the line (the other, facing away, is in
    // the receiver's plane and no occluder of it, as for the oracle: stress seed 50 snapped).
    bool hitIsReceiver = false;  // the nearest hit (always among the hits) is a receiver's polygon
    for (const auto& [t, o] : hits) {
      if (t > hitT + m_ctx.eeeTouch) continue;
      const int r = receiverOf(m_ctx.occluders[o].polygon);
      if (o == hitOcc) hitIsReceiver = r >= 0;
      if (r < 0 || m_ctx.receivers[r].plane.value(l) < -m_ctx.eeeTouch) continue;  // light point behind it
      st.reason = 0;
      st.valid = true;
      st.blocker = o;
      st.receiver = r;
      st.p = l + w * hitT;
      return st;
    }
    st.reason = hitIsReceiver ? 10 : 9;
    return st;
  }

 private:
  /// The receiver of a polygon, -1 if it is none.
  int receiverOf(int polygon) const { return m_ctx.receiverOfPolygon[polygon]; }
  bool insideLight(const Vec3& l) const {
    const auto& L = m_ctx.lightVertices;
    for (size_t i = 0; i < L.size(); ++i) {
      const Vec3 e = L[(i + 1) % L.size()] - L[i];
      if (dot(cross(e, l - L[i]), m_ctx.lightPlane.n) < -m_ctx.eeeTouch * length(e)) return false;
    }
    return true;
  }
  /// Signed distance of q (on the polygon's plane) inside the convex polygon (positive inside).
  static double insideMargin(const Occluder& o, const Vec3& q) {
    double m = INFINITY;
    const auto& v = o.vertices;
    for (size_t i = 0; i < v.size(); ++i) {
      const Vec3 e = v[(i + 1) % v.size()] - v[i];
      const double l = length(e);
      if (l == 0) continue;
      m = std::min(m, dot(cross(e, q - v[i]), o.plane.n) / l);
    }
    return m;
  }
  bool nearGenerator(const Vec3& q) const {
    for (const Segment3& s : m_edges)
      if (distanceToLine(q, s.a, s.b) <= m_ctx.eeeTouch) return true;
    return false;
  }

  const LightContext& m_ctx;
  std::array<Segment3, 3> m_edges;
  std::array<double, 3> m_endSlack{0, 0, 0};  ///< per generator: how far outside [0, 1] its s may be
  bool m_lightEdge = false;
};

}  // namespace

/// The potential silhouette edges (other than the surface's own) within 1e-5 × scene diagonal of the line
/// (l, w): the edges a critical line grazes where it becomes obstructed (or changes receiver).
std::vector<int> grazedEdges(const LightContext& ctx, const std::array<int, 3>& own, const Vec3& l, const Vec3& w) {
  std::vector<int> out;
  const double near = tol::kGrazeDistance * ctx.scale;
  thread_local std::vector<int> candidates;  // the edges whose box comes within `near` of the line
  ctx.edgeTree.alongLine(l, w, -INFINITY, INFINITY, near + ctx.cullPad, candidates);
  for (int e : candidates) {
    if (!ctx.edges[e].potential || e == own[0] || e == own[1] || e == own[2]) continue;
    const Vec3 a = ctx.vertices[ctx.edges[e].a], b = ctx.vertices[ctx.edges[e].b];
    // Distance between the line and the segment (closest point of the edge's line, clamped to the edge)
    const Vec3 d = b - a;
    const Vec3 n = cross(d, w);
    const double nn = dot(n, n);
    double t = 0;
    if (nn > tol::kLinePlaneParallel * tol::kLinePlaneParallel * dot(d, d)) t = std::clamp(dot(cross(l - a, w), n) / nn, 0.0, 1.0);
    const double dist = length(cross(a + d * t - l, w));
    if (dist < near) out.push_back(e);
  }
  return out;
}

namespace {

struct Chord {
  int receiver;
  Vec3 a, b;
};
using Seed = std::pair<Vec3, Vec3>;  ///< a line (point, direction) of the surface, from the tagging
struct TripleResult {
  std::vector<Chord> chords;
  std::vector<std::pair<std::array<int, 3>, Seed>> tags;  ///< triples of lines grazing a fourth edge
};

/// Two occluder edges sharing a vertex or parallel: every line meeting both passes through the vertex
/// (the EV surfaces of that vertex) or lies in their plane (the coplanar event), so the line through a
/// parameter point is undefined or rounding noise. (Edges crossing at an interior point Q are kept: their
/// surface is the pencil of lines through Q, an apparent vertex that no EV enumerates.)
bool degenerateTriple(const LightContext& ctx, const std::array<int, 3>& triple) {
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      if (triple[i] < 0 || triple[j] < 0) continue;
      const Edge& a = ctx.edges[triple[i]];
      const Edge& b = ctx.edges[triple[j]];
      if (a.a == b.a || a.a == b.b || a.b == b.a || a.b == b.b) return true;
      const Vec3 da = ctx.vertices[a.b] - ctx.vertices[a.a], db = ctx.vertices[b.b] - ctx.vertices[b.a];
      if (length(cross(da, db)) <= tol::kParallelSine * length(da) * length(db)) return true;  // parallel
    }
  return false;
}

TripleResult traceTriple(const LightContext& ctx, const std::array<int, 3>& triple, const std::vector<Seed>& seeds,
                         double chord) {
  constexpr int kSamples = 32;  // besides the critical parameters: a safety net
  constexpr int kMaxDepth = 24;
  TripleResult result;
  if (degenerateTriple(ctx, triple)) return result;
  Seed current;
  auto tag = [&](int x, int y, int z) {
    if (x == y || y == z || x == z) return;
    std::array<int, 3> t{x, y, z};
    std::sort(t.begin(), t.end());
    if (t[1] < 0) return;  // at most one light edge
    result.tags.push_back({t, current});
  };
  // Parameter edge first: the light edge (negative id) is already first in sorted order
  EeeSurface surface(ctx, triple);
  // Uniform samples, plus samples around the seed lines (a seed is a line of the surface, usually at the
  // end of a run of valid lines, which may be shorter than the sample spacing: down to ~1e-11 of the
  // parameter edge where an occluder edge lies a hair in front of the light along a light edge, stress
  // seed 56: a ceiling panel 1.6e-12 below a flush light and overlapping it by 1e-11)
  std::vector<double> us;
  for (int k = 0; k <= kSamples; ++k) us.push_back(static_cast<double>(k) / kSamples);
  for (const Seed& sd : seeds) {
    const double u = surface.parameterOf(sd.first, sd.second);
    if (!std::isfinite(u)) continue;
    for (double du : tol::kSeedOffsets)
      for (double sign : {-1.0, 1.0}) us.push_back(std::clamp(u + sign * du, 0.0, 1.0));
  }
  // Both sides of every parameter where the state may change (a few ulps away: the state there is decided
  // with the validity test's tolerances, which move its change by about that much)
  for (double c : surface.criticalParameters())
    for (double sign : {-1.0, 1.0}) us.push_back(std::clamp(c + sign * tol::kParameterUlps, 0.0, 1.0));
  std::sort(us.begin(), us.end());
  us.erase(std::unique(us.begin(), us.end()), us.end());
  std::vector<LineState> states;
  for (double u : us) states.push_back(surface.at(u));
  // Runs hidden beside a transition: between two samples of different states the lines may pass
  // through a third, a run narrower than the spacing next to the run that ends there (stress seed 0:
  // lines between two table legs reaching the floor over 2e-5 of u, between runs on each leg). Each
  // transition is bisected from both sides; a third state just past it is sampled, and its own
  // transitions examined in the next pass.
  // Both ends of each bisection are kept as samples, so that the runs' ends below need no second
  // bisection.
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<double> extra;
    bool third = false;
    auto across = [&](double good, double bad, const LineState& from, const LineState& to) {
      for (int it = 0; it < 60 && std::fabs(bad - good) > tol::kParameterResolution; ++it) {
        const double m = 0.5 * (good + bad);
        (surface.at(m).sameOutcome(from) ? good : bad) = m;
      }
      extra.push_back(good);
      extra.push_back(bad);
      if (!surface.at(bad).sameOutcome(to)) third = true;
    };
    for (size_t i = 0; i + 1 < us.size(); ++i) {
      if (states[i].sameOutcome(states[i + 1])) continue;
      across(us[i], us[i + 1], states[i], states[i + 1]);
      across(us[i + 1], us[i], states[i + 1], states[i]);
    }
    if (extra.empty()) break;
    for (double u : extra) us.push_back(u);
    std::vector<size_t> order(us.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return us[a] < us[b]; });
    std::vector<double> sortedU;
    std::vector<LineState> sortedS;
    for (size_t i : order) {
      if (!sortedU.empty() && sortedU.back() == us[i]) continue;
      sortedU.push_back(us[i]);
      sortedS.push_back(i < states.size() ? states[i] : surface.at(us[i]));
    }
    us.swap(sortedU);
    states.swap(sortedS);
    if (!third) break;
  }
  // Runs of valid lines on one receiver, their ends located by bisection
  size_t k = 0;
  while (k < states.size()) {
    if (!states[k].valid) {
      ++k;
      continue;
    }
    size_t j = k;
    while (j + 1 < states.size() && states[j + 1] == states[k]) ++j;
    // The edges the end lines graze (below u0, above u1): the tags here, the exact ends (exactEnd) below
    std::vector<int> grazed0, grazed1;
    auto bisect = [&](double good, double bad, std::vector<int>& grazed) {
      for (int it = 0; it < 60 && std::fabs(bad - good) > tol::kParameterResolution; ++it) {
        const double m = 0.5 * (good + bad);
        (surface.at(m) == states[k] ? good : bad) = m;
      }
      // The line at the end grazes an edge of the obstructing occluder, or of the receiver it leaves
      // for another (the lines beyond are valid on that one): the lines meeting it and two of this
      // surface's edges form another EEE surface (stress seed 316: lines passing over the end edge of a
      // bar's top onto the wall behind, the surface of that edge with the other two never traced)
      const LineState sb = surface.at(bad), sg = surface.at(good);
      current = {sg.l, sg.w};
      if (sg.valid && !(sb == sg)) grazed = grazedEdges(ctx, triple, sg.l, sg.w);
      for (int e4 : grazed) {
        tag(triple[0], triple[1], e4);
        tag(triple[0], triple[2], e4);
        tag(triple[1], triple[2], e4);
      }
      return good;
    };
    double u0 = k > 0 ? bisect(us[k], us[k - 1], grazed0) : us[k];
    double u1 = j + 1 < states.size() ? bisect(us[j], us[j + 1], grazed1) : us[j];
    // An ill-conditioned parametrisation: the run is narrow in u while its lines sweep far along another
    // edge of the triple (an occluder edge a hair in front of the light along the parameter edge, stress
    // seed 56: 1e-11 of u for the whole height of a wall). u then cannot resolve the conic, nor its ends
    // (the end bisected to an ulp of u stopped 2.8e-4 short of the wall's floor). Such a run is traced by
    // the edge along which its lines sweep farthest, its ends found again there.
    const EeeSurface* surf = &surface;
    std::optional<EeeSurface> alt;
    {
      const LineState s0 = surface.at(u0), s1 = surface.at(u1);
      double bestExtent = 1e3 * (u1 - u0), b0 = 0, b1 = 0;
      int best = 0;
      for (int e = 1; e < 3 && s0 == states[k] && s1 == states[k]; ++e) {
        std::array<int, 3> perm = triple;
        std::swap(perm[0], perm[e]);
        const EeeSurface cand(ctx, perm);
        const double p0 = cand.parameterOf(s0.l, s0.w), p1 = cand.parameterOf(s1.l, s1.w);
        if (std::isfinite(p0) && std::isfinite(p1) && std::fabs(p1 - p0) > bestExtent)
          bestExtent = std::fabs(p1 - p0), best = e, b0 = std::min(p0, p1), b1 = std::max(p0, p1);
      }
      if (best > 0) {
        std::array<int, 3> perm = triple;
        std::swap(perm[0], perm[best]);
        alt.emplace(ctx, perm);
        const EeeSurface& a = *alt;
        const auto same = [&](double v) { return a.at(v) == states[k]; };
        b0 = std::clamp(b0, 0.0, 1.0);
        b1 = std::clamp(b1, 0.0, 1.0);
        if (same(b0) && same(b1) && b1 > b0) {
          // Each end moved outward until the state changes (steps doubling from an ulp), then bisected
          // to adjacent doubles
          const auto outward = [&](double inner, double dir) {
            double good = inner, step = tol::kParameterFirstStep;
            for (;;) {
              const double probe = std::clamp(inner + dir * step, 0.0, 1.0);
              if (!same(probe)) {
                double bad = probe;
                for (int it = 0; it < 80; ++it) {
                  const double m = 0.5 * (good + bad);
                  if (m == good || m == bad) break;
                  (same(m) ? good : bad) = m;
                }
                return good;
              }
              good = probe;
              if (probe == 0.0 || probe == 1.0) return probe;
              step *= 2;
            }
          };
          u0 = outward(b0, -1);
          u1 = outward(b1, 1);
          surf = &a;
        } else {
          alt.reset();
        }
      }
    }
    const EeeSurface& run = *surf;
    // The exact end of a run that stops where its lines begin to land on the polygon of a fourth edge e4
    // (or to leave it): the validity test counts a hit within kEeeTouch of e4 as a hit, so the bisected end
    // is where the line passes kEeeTouch from e4, which moves it along the receiver by kEeeTouch × the
    // lever arm ÷ the sine of the angle at which the surface's lines sweep past e4: unbounded. Near-parallel
    // edges make it large (stress seed 832: a box's corner edge 5e-3 from the parallel edge of the box it
    // touches, the EEE curve through one of them stopped 6e-4 × diagonal short of where both meet the
    // plane of the two, far beyond the gap joins; the face wrapped round the end). Every line between the
    // bisected end and the parameter where the line meets e4 exactly passes within kEeeTouch of e4, as
    // undecidable as the end itself, so the run is continued over them to that parameter, on its own
    // receiver's plane (conservative: the curve overshoots by at most the touch, it no longer stops short).
    // Only while the samples in between keep the first bad sample's outcome (nothing else changes there).
    const auto exactEnd = [&](double uEnd, size_t badSample, int dir, const std::vector<int>& grazed) -> double {
      if (surf != &surface) return NAN;
      Vec3 l, w;
      if (!run.lineAt(uEnd, l, w)) return NAN;
      const double touch = 4 * ctx.eeeTouch;
      const auto lineDistance = [](const Vec3& p, const Vec3& along, const Vec3& a, const Vec3& d) {
        const Vec3 n = cross(along, d);
        const double nl = length(n);
        return nl > 0 ? std::fabs(dot(a - p, n)) / nl : length(cross(a - p, along));
      };
      double best = NAN;
      for (int e4 : grazed) {
        const Vec3 a = ctx.vertices[ctx.edges[e4].a], d = ctx.vertices[ctx.edges[e4].b] - a;
        if (!(lineDistance(l, w, a, d) <= touch)) continue;
        for (double uc : run.meetingLine(a, d, true)) {
          if (!((uc - uEnd) * dir > 0) || (std::isfinite(best) && (uc - best) * dir >= 0)) continue;
          bool grazing = true;  // every line in between passes within the touch of e4 (8 samples)
          for (int q = 1; q < 8 && grazing; ++q) {
            Vec3 lm, wm;
            grazing = run.lineAt(uEnd + (uc - uEnd) * q / 8, lm, wm) && lineDistance(lm, wm, a, d) <= touch;
          }
          if (!grazing) continue;
          bool same = true;
          for (long i = static_cast<long>(badSample); i >= 0 && i < static_cast<long>(us.size()) && (us[i] - uc) * dir < 0; i += dir)
            same = same && states[i].sameOutcome(states[badSample]);
          if (same) best = uc;
        }
      }
      return best;
    };
    // Adaptive polyline: split a chord while the conic strays from it by more than the tolerance
    std::vector<Vec3> pts;
    // The parametrisation by u can be far from uniform along the conic (a half of the u range may cover
    // a few per cent of the arc), so the deviation is tested at the quarter points too, not only at the
    // u midpoint; the midpoints found are passed to the halves.
    std::function<void(double, const Vec3&, double, const Vec3&, const LineState&, int)> refine =
        [&](double ua, const Vec3& pa, double ub, const Vec3& pb, const LineState& sm, int depth) {
          const double um = 0.5 * (ua + ub);
          if (sm == states[k] && depth < kMaxDepth) {
            const LineState sq1 = run.at(0.5 * (ua + um)), sq3 = run.at(0.5 * (um + ub));
            // Far from the middle of the chord in space: the u midpoint says little about the deviation
            const double la = length(sm.p - pa), lb = length(sm.p - pb);
            const bool skewed = std::max(la, lb) > 3 * std::min(la, lb) && la + lb > 16 * chord;
            const bool far = depth < 1 || skewed || distanceToLine(sm.p, pa, pb) > chord ||
                             (sq1 == states[k] && distanceToLine(sq1.p, pa, pb) > chord) ||
                             (sq3 == states[k] && distanceToLine(sq3.p, pa, pb) > chord);
            if (far) {
              refine(ua, pa, um, sm.p, sq1, depth + 1);
              refine(um, sm.p, ub, pb, sq3, depth + 1);
              return;
            }
          }
          pts.push_back(pb);
        };
    // The lines between a run's end and its exact end (exactEnd), on the run's receiver's plane. An exact
    // end within the chord tolerance of the bisected one adds nothing (the end chord's extension below
    // covers it) and is left out: a last chord of rounding length would give that extension a random
    // direction (stress seeds 298 and 366)
    const Plane& receiverPlane = ctx.receivers[states[k].receiver].plane;
    const auto onReceiver = [&](double u, Vec3& p) {
      Vec3 l, w;
      if (!run.lineAt(u, l, w)) return false;
      const double den = dot(receiverPlane.n, w);
      if (!(std::fabs(den) > 0)) return false;
      p = l + w * ((receiverPlane.d - dot(receiverPlane.n, l)) / den);
      return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    };
    // false where the curve cannot be followed to the chord tolerance within kBeyondDepth halvings: its
    // points there are rounding noise (stress seed 657: 4e-15 of u near the end of a light edge swept 0.13
    // of the receiver), and the continuation is dropped
    constexpr int kBeyondDepth = 12;
    std::function<bool(double, const Vec3&, double, const Vec3&, int, std::vector<Vec3>&)> refineBeyond =
        [&](double ua, const Vec3& pa, double ub, const Vec3& pb, int depth, std::vector<Vec3>& to) {
          Vec3 pm;
          if (!onReceiver(0.5 * (ua + ub), pm)) return false;
          if (depth < 1 || distanceToLine(pm, pa, pb) > chord) {
            if (depth >= kBeyondDepth) return false;
            return refineBeyond(ua, pa, 0.5 * (ua + ub), pm, depth + 1, to) && refineBeyond(0.5 * (ua + ub), pm, ub, pb, depth + 1, to);
          }
          to.push_back(pb);
          return true;
        };
    const LineState s0 = run.at(u0), s1 = run.at(u1);
    if (s0 == states[k] && s1 == states[k] && u1 > u0) {
      if (k > 0) {  // continued below u0 to its exact end: the points from there up to (not including) s0.p
        const double uc = exactEnd(u0, k - 1, -1, grazed0);
        Vec3 pc;
        if (std::isfinite(uc) && onReceiver(uc, pc) && length(pc - s0.p) > chord) {
          std::vector<Vec3> beyond;
          if (refineBeyond(u0, s0.p, uc, pc, 0, beyond)) pts.assign(beyond.rbegin(), beyond.rend());
        }
      }
      pts.push_back(s0.p);
      refine(u0, s0.p, u1, s1.p, run.at(0.5 * (u0 + u1)), 0);
      if (j + 1 < states.size()) {
        const double uc = exactEnd(u1, j + 1, 1, grazed1);
        Vec3 pc;
        std::vector<Vec3> beyond;
        if (std::isfinite(uc) && onReceiver(uc, pc) && length(pc - s1.p) > chord && refineBeyond(u1, s1.p, uc, pc, 0, beyond))
          pts.insert(pts.end(), beyond.begin(), beyond.end());
      }
      // A run ending inside the parameter range ends where its line starts passing an edge end or
      // grazing a fourth edge: there it meets the traces of those events, but the tolerances of the
      // validity test (kEeeTouch at the blockers) move the bisected end by up to kEeeTouch × the lever arm
      // from the blocker to the receiver, short of the other trace. Extend the polyline along its end
      // chord by the chord tolerance (conservative: it overshoots, a dangling end splits nothing).
      // Every chord is clipped to the receiver's front part (convex): the lines' receiver points may be up
      // to kEeeTouch outside it (the hit test's tolerance), and a point a hair outside would be inserted into
      // the boundary (T-junction) and push it out.
      if (pts.size() >= 2) {
        auto extend = [&](const Vec3& end, const Vec3& inner) {
          const Vec3 d = end - inner;
          const double l = length(d);
          return l > 0 ? end + d * (chord / l) : end;
        };
        if (u0 > 0) pts.front() = extend(pts[0], pts[1]);
        if (u1 < 1) pts.back() = extend(pts[pts.size() - 1], pts[pts.size() - 2]);
      }
      // A line reaching the receiver where a coplanar receiver overlaps it reaches that one too (the hit
      // test gives the line to one of them only): the chords go to each, clipped to its front part
      // (stress seed 50: a wall and a box side snapped into one plane, the EEE curve on both).
      const int receiver = states[k].receiver;
      for (size_t r = 0; r <= ctx.coplanarReceivers[receiver].size(); ++r) {
        const int to = r == 0 ? receiver : ctx.coplanarReceivers[receiver][r - 1];
        const std::vector<Plane> sides = frontSides(ctx.receivers[to]);
        for (size_t i = 0; i + 1 < pts.size(); ++i) {
          Vec3 A = pts[i], B = pts[i + 1];
          bool inside = true;
          for (const Plane& side : sides) inside = inside && clipSegment(A, B, side, 0.0);
          if (inside && A != B) result.chords.push_back({to, A, B});
        }
      }
    }
    k = j + 1;
  }
  return result;
}

}  // namespace

/// The triples (light edge, e1, e2) of the occluder edges e1 < e2 whose segments nearly meet
/// (tol::kNearMeeting), and (e0, e1, e2) for each occluder edge e0 of a traced non-source EV event with a
/// vertex of e1 or e2 (the surfaces near that event's plane, as the light edges' are near the EV planes),
/// sorted.
static std::vector<std::array<int, 3>> nearMeetingTriples(const LightContext& ctx, const std::vector<DmGenerator>& generators) {
  const double near = tol::kNearMeeting * ctx.scale;
  std::map<int, std::vector<int>> nonSourceEdges;  // vertex → the edges of its traced non-source EV events
  for (const DmGenerator& g : generators)
    if (g.type == DmEventType::kEVNonSource && g.c == -1) nonSourceEdges[g.b].push_back(g.a);
  std::set<std::array<int, 3>> out;
  std::vector<int> candidates;
  const int lightEdges = static_cast<int>(ctx.lightVertices.size());
  for (int e = 0; e < static_cast<int>(ctx.edges.size()); ++e) {
    if (!ctx.edges[e].potential) continue;
    const Vec3 a = ctx.vertices[ctx.edges[e].a], b = ctx.vertices[ctx.edges[e].b];
    ctx.edgeTree.alongLine(a, b - a, 0, 1, near + ctx.cullPad, candidates);
    for (int f : candidates) {
      if (f <= e || !ctx.edges[f].potential) continue;
      const std::array<int, 3> pair{-1, e, f};
      if (degenerateTriple(ctx, pair)) continue;  // a shared vertex or parallel: EV and coplanar events
      const Vec3 c = ctx.vertices[ctx.edges[f].a], d = ctx.vertices[ctx.edges[f].b];
      if (!(segmentDistance(a, b, c, d) <= near)) continue;
      for (int i = 0; i < lightEdges; ++i) out.insert({-1 - i, e, f});
      for (int v : {ctx.edges[e].a, ctx.edges[e].b, ctx.edges[f].a, ctx.edges[f].b}) {
        const auto it = nonSourceEdges.find(v);
        if (it == nonSourceEdges.end()) continue;
        for (int e0 : it->second) {
          if (e0 == e || e0 == f) continue;
          std::array<int, 3> t{e0, e, f};
          std::sort(t.begin(), t.end());
          out.insert(t);
        }
      }
    }
  }
  return {out.begin(), out.end()};
}

void traceEeeEvents(const LightContext& ctx, EventSet& out) {
  const double chord = tol::kEeeChord * ctx.scale;
  constexpr size_t kMaxTriples = 20000;
  // Worklist in rounds (deterministic: each round is traced in parallel and merged in order): the
  // tagged triples, then the triples of lines found grazing a fourth edge while tracing
  std::map<std::array<int, 3>, std::vector<Seed>> done(ctx.eeeTags.begin(), ctx.eeeTags.end());
  std::vector<std::array<int, 3>> round;
  for (const auto& [t, seeds] : ctx.eeeTags) round.push_back(t);
  // The nearly meeting pairs' triples come once the tagged ones are exhausted, those not traced by then
  // (with no seed lines: a triple that the tracing tags gets its seeds, stress seed 942)
  std::vector<std::array<int, 3>> nearMeeting = nearMeetingTriples(ctx, out.generators);
  std::map<std::array<int, 3>, std::vector<Seed>> pending;
  for (;;) {
    if (round.empty()) {
      for (const auto& t : nearMeeting)
        if (done.size() < kMaxTriples && done.emplace(t, std::vector<Seed>{}).second) round.push_back(t);
      nearMeeting.clear();
      if (round.empty()) break;
    }
    std::vector<TripleResult> results(round.size());
    tbb::parallel_for(size_t(0), round.size(), [&](size_t i) { results[i] = traceTriple(ctx, round[i], done[round[i]], chord); });
    std::vector<std::array<int, 3>> next;
    for (size_t i = 0; i < round.size(); ++i) {
      ++out.counts.eeeTriples;
      const TripleResult& r = results[i];
      ctx.eeeTraced[round[i]] = static_cast<int>(r.chords.size());
      if (!r.chords.empty()) {
        const int genId = static_cast<int>(out.generators.size());
        out.generators.push_back({DmEventType::kEEE, round[i][0], round[i][1], round[i][2]});
        out.counts.surfaces[static_cast<int>(DmEventType::kEEE)]++;
        for (const Chord& c : r.chords) {
          out.traces[c.receiver].push_back({c.a, c.b, genId});
          out.counts.traces[static_cast<int>(DmEventType::kEEE)]++;
        }
      }
      for (const auto& [t, seed] : r.tags) {
        if (done.count(t)) continue;  // already traced (or queued this round)
        auto& seeds = pending[t];
        if (seeds.size() < LightContext::kMaxSeeds) seeds.push_back(seed);
      }
    }
    for (auto& [t, seeds] : pending) {
      if (done.size() >= kMaxTriples) break;
      done[t] = std::move(seeds);
      next.push_back(t);
    }
    pending.clear();
    round.swap(next);
  }
}

static const char* kReasonNames[] = {"",           "degenerate", "parallel",     "off edge 1",     "off edge 2",     "off light",
                                     "light beyond", "obstructed", "no hit",      "not a receiver", "behind receiver"};

std::string describeTriple(const LightContext& ctx, const std::array<int, 3>& triple, int samples, const Vec3* x) {
  std::string out;
  char buf[256];
  EeeSurface surface(ctx, triple);
  auto tag = ctx.eeeTags.find(triple);
  auto tr = ctx.eeeTraced.find(triple);
  std::snprintf(buf, sizeof buf, "triple (%d %d %d): tagged %s, traced %s (%d chords)\n", triple[0], triple[1], triple[2],
                tag != ctx.eeeTags.end() ? "yes" : "no", tr != ctx.eeeTraced.end() ? "yes" : "no",
                tr != ctx.eeeTraced.end() ? tr->second : 0);
  out += buf;
  if (tag != ctx.eeeTags.end())
    for (const Seed& sd : tag->second) {
      std::snprintf(buf, sizeof buf, "  seed u = %.17g\n", surface.parameterOf(sd.first, sd.second));
      out += buf;
    }
  LineState prev;
  double start = 0;
  double nearest = INFINITY, nearestU = -1;
  for (int k = 0; k <= samples; ++k) {
    const double u = static_cast<double>(k) / samples;
    const LineState st = surface.at(u);
    if (x && st.valid && length(st.p - *x) < nearest) nearest = length(st.p - *x), nearestU = u;
    if (k > 0 && (st == prev) && st.blocker == prev.blocker && st.reason == prev.reason && k < samples) continue;
    if (k > 0) {
      const LineState sa = surface.at(start), sb = surface.at(static_cast<double>(k - 1) / samples);
      if (prev.valid) {
        std::snprintf(buf, sizeof buf, "    from p (%.9f %.9f %.9f) to p (%.9f %.9f %.9f)\n", sa.p.x, sa.p.y, sa.p.z, sb.p.x, sb.p.y, sb.p.z);
        out += buf;
        auto refineEnd = [&](double good, double bad) {
          for (int it = 0; it < 60 && std::fabs(bad - good) > tol::kParameterResolution; ++it) {
            const double m = 0.5 * (good + bad);
            (surface.at(m) == prev ? good : bad) = m;
          }
          const LineState sg = surface.at(good), sbad = surface.at(bad);
          std::snprintf(buf, sizeof buf, "    end u %.17g p (%.12f %.12f %.12f), beyond: %s\n", good, sg.p.x, sg.p.y, sg.p.z,
                        kReasonNames[sbad.reason]);
          out += buf;
        };
        if (start > 0) refineEnd(start, start - 1.0 / samples);
        if (k < samples || !(st == prev)) refineEnd(static_cast<double>(k - 1) / samples, u);
      }
      std::snprintf(buf, sizeof buf, "  u [%.9f, %.9f]: %s %s receiver %d blocker %d\n", start, u, prev.valid ? "VALID" : "invalid",
                    kReasonNames[prev.reason],
                    prev.receiver >= 0 ? ctx.receivers[prev.receiver].polygon : -1,
                    prev.blocker >= 0 ? ctx.occluders[prev.blocker].polygon : -1);
      out += buf;
    }
    prev = st;
    start = u;
  }
  if (x && nearestU >= 0) {
    double lo = std::max(0.0, nearestU - 2.0 / samples), hi = std::min(1.0, nearestU + 2.0 / samples);
    auto dist = [&](double u) {
      const LineState st = surface.at(u);
      return st.valid ? length(st.p - *x) : INFINITY;
    };
    for (int it = 0; it < 200; ++it) {
      const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
      (dist(a) < dist(b) ? hi : lo) = (dist(a) < dist(b) ? b : a);
    }
    nearest = dist(0.5 * (lo + hi));
    nearestU = 0.5 * (lo + hi);
  }
  if (x) {
    std::snprintf(buf, sizeof buf, "  nearest valid line's point to x: %.3g at u = %.9f\n", nearest, nearestU);
    out += buf;
  }
  return out;
}

}  // namespace penumbra::dm
