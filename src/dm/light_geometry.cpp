// The geometry of one light's events shared by events.cpp (VE, EV, the pencils) and eee.cpp (EEE
// surfaces): angle intervals, pencils of lines, polygon and segment clipping against planes. Kept apart
// so that the two tracers depend on it and eee.cpp does not call back into events.cpp.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dm/events_internal.h"
#include "geometry/polygon.h"

namespace penumbra::dm {

constexpr double kHalfPi = std::numbers::pi / 2;

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  for (const auto& [alo, ahi] : a)
    for (const auto& [blo, bhi] : b) {
      const double lo = std::max(alo, blo), hi = std::min(ahi, bhi);
      if (lo < hi) out.push_back({lo, hi});
    }
  std::sort(out.begin(), out.end());
  return out;
}

void subtractOpen(Intervals& a, double lo, double hi) {
  if (!(lo < hi)) return;
  // Most removals miss every interval: no allocation then
  bool overlaps = false;
  for (const auto& [alo, ahi] : a) overlaps = overlaps || !(ahi <= lo || alo >= hi);
  if (!overlaps) return;
  Intervals out;
  for (const auto& [alo, ahi] : a) {
    if (ahi <= lo || alo >= hi) {
      out.push_back({alo, ahi});
      continue;
    }
    if (alo < lo) out.push_back({alo, lo});
    if (ahi > hi) out.push_back({hi, ahi});
  }
  a.swap(out);
}

Intervals Pencil::seen(const Vec3& A, const Vec3& B) const {
  const Vec3 a = A - c, b = B - c;
  const double ax = dot(a, e0), ay = dot(a, e1), bx = dot(b, e0), by = dot(b, e1);
  const double len = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
  if (len <= touch) return {};
  // Lines through c on the segment's own line meet it in more than a point only along that line
  if (std::fabs(ax * by - ay * bx) / len <= touch) return {};
  const double ta = std::atan2(ay, ax), tb = std::atan2(by, bx);
  // The angle the segment subtends: tb − ta wrapped to [−π, π] (both in [−π, π])
  double wrapped = tb - ta;
  if (wrapped > std::numbers::pi) wrapped -= 2 * std::numbers::pi;
  else if (wrapped < -std::numbers::pi) wrapped += 2 * std::numbers::pi;
  const double arc = std::fabs(wrapped);
  auto undirected = [](double t) {
    if (t > kHalfPi) return t - std::numbers::pi;
    if (t <= -kHalfPi) return t + std::numbers::pi;
    return t;
  };
  const double pa = undirected(ta), pb = undirected(tb);
  const double lo = std::min(pa, pb), hi = std::max(pa, pb);
  if (std::fabs((hi - lo) - arc) <= std::fabs((std::numbers::pi - (hi - lo)) - arc)) return {{lo, hi}};
  return {{-kHalfPi, lo}, {hi, kHalfPi}};
}

double Pencil::angle(const Vec3& q) const {
  const Vec3 a = q - c;
  double x = dot(a, e0), y = dot(a, e1);
  if (x < 0) x = -x, y = -y;
  return std::atan2(y, x);
}

bool cutPolygon(const std::vector<Vec3>& v, const Plane& plane, double tol, Vec3& A, Vec3& B, bool* crosses) {
  const size_t n = v.size();
  std::array<double, 64> fs{};
  std::vector<double> fbig;
  double* f = fs.data();
  if (n > fs.size()) {
    fbig.resize(n);
    f = fbig.data();
  }
  bool pos = false, neg = false, off = false;
  for (size_t i = 0; i < n; ++i) {
    f[i] = plane.value(v[i]);
    pos |= f[i] > tol;
    neg |= f[i] < -tol;
    off |= std::fabs(f[i]) > tol;
  }
  if (!off) return false;  // coplanar: the caller decides
  if (crosses) *crosses = pos && neg;
  if (!(pos && neg)) {
    // Touching at vertices only (or not at all)
    int count = 0;
    for (size_t i = 0; i < n; ++i)
      if (std::fabs(f[i]) <= tol) (count++ == 0 ? A : B) = v[i];
    if (count == 0) return false;
    if (count == 1) B = A;
    return true;
  }
  std::array<Vec3, 8> pts;
  int count = 0;
  for (size_t i = 0; i < n && count < 8; ++i) {
    const size_t j = (i + 1) % n;
    if (std::fabs(f[i]) <= tol) pts[count++] = v[i];
    if ((f[i] < -tol && f[j] > tol) || (f[i] > tol && f[j] < -tol)) {
      const double t = f[i] / (f[i] - f[j]);
      if (count < 8) pts[count++] = lerp(v[i], v[j], t);
    }
  }
  if (count == 0) return false;
  // The two points farthest apart
  int ia = 0, ib = 0;
  double best = -1;
  for (int i = 0; i < count; ++i)
    if (double d = lengthSquared(pts[i] - pts[0]); d > best) best = d, ib = i;
  best = -1;
  for (int i = 0; i < count; ++i)
    if (double d = lengthSquared(pts[i] - pts[ib]); d > best) best = d, ia = i;
  A = pts[ia];
  B = pts[ib];
  return true;
}

bool clipSegment(Vec3& A, Vec3& B, const Plane& plane, double tol) {
  const double fa = plane.value(A), fb = plane.value(B);
  if (fa < -tol && fb < -tol) return false;
  if (fa >= -tol && fb >= -tol) return true;
  const double t = fa / (fa - fb);
  const Vec3 x = lerp(A, B, t);
  if (fa < -tol) A = x;
  else B = x;
  return true;
}

std::vector<Plane> frontSides(const Receiver& rc) {
  const auto& poly = rc.front;
  const Vec3 centre = polygonCentroid(poly);
  std::vector<Plane> sides;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Vec3 a = poly[k], b = poly[(k + 1) % poly.size()];
    Vec3 inward = cross(rc.plane.n, b - a);
    if (dot(inward, centre - a) < 0) inward = -inward;
    inward = normalize(inward);
    sides.push_back({inward, dot(inward, a)});
  }
  return sides;
}

double distanceToLine(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l = length(d);
  if (l == 0) return length(p - a);
  return length(cross(p - a, d)) / l;
}

double segmentDistance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = d - c, w = a - c;
  const double uu = dot(u, u), vv = dot(v, v), uv = dot(u, v), uw = dot(u, w), vw = dot(v, w);
  if (!(uu > 0) || !(vv > 0)) {  // a point: the distance to the other segment (or point)
    if (!(uu > 0) && !(vv > 0)) return length(w);
    const Vec3& p = uu > 0 ? c : a;
    const Vec3 o = uu > 0 ? a : c, e = uu > 0 ? u : v;
    const double t = std::clamp(dot(p - o, e) / dot(e, e), 0.0, 1.0);
    return length(o + e * t - p);
  }
  // s on [a, b], t on [c, d]: the unclamped minimum, then each parameter clamped and the other re-solved
  const double den = uu * vv - uv * uv;
  double s = den > 0 ? std::clamp((uv * vw - vv * uw) / den, 0.0, 1.0) : 0.0;
  double t = std::clamp((uv * s + vw) / vv, 0.0, 1.0);
  s = std::clamp((uv * t - uw) / uu, 0.0, 1.0);
  return length(a + u * s - (c + v * t));
}

}  // namespace penumbra::dm
