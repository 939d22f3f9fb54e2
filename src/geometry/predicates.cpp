#include "geometry/predicates.h"

#include <cmath>
#include <initializer_list>
#include <limits>

namespace penumbra {
namespace {

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;  // u = 2^−53

/// a + b = s + e exactly (Knuth's two-sum).
inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

/// a · b = p + e exactly (fma; exact barring underflow).
inline void twoProduct(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

/// An expansion: a sum of non-overlapping doubles in increasing magnitude (Shewchuk's Grow-Expansion).
struct Expansion {
  double c[32];
  int size = 0;
  void add(double b) {
    int k = 0;
    for (int i = 0; i < size; ++i) {
      double s, e;
      twoSum(b, c[i], s, e);
      b = s;
      if (e != 0) c[k++] = e;
    }
    if (b != 0) c[k++] = b;
    size = k;
  }
  double value() const {  // rounded sum, smallest first: within a few ulps (non-overlapping terms)
    double s = 0;
    for (int i = 0; i < size; ++i) s += c[i];
    return s;
  }
};

double exactPlaneValue(const Vec3& n, const Vec3& x, const Vec3& v) {
  Expansion e;
  for (int i = 0; i < 3; ++i) {
    double d, dl, p, pe;
    twoSum(v[i], -x[i], d, dl);
    twoProduct(n[i], d, p, pe);
    e.add(pe);
    e.add(p);
    if (dl != 0) {
      twoProduct(n[i], dl, p, pe);
      e.add(pe);
      e.add(p);
    }
  }
  return e.value();
}

/// x · y of two-term expansions (xh + xl)(yh + yl) added to e: four exact products, eight terms.
void addProduct(Expansion& e, double xh, double xl, double yh, double yl, double sign) {
  for (const double a : {xh, xl})
    for (const double b : {yh, yl}) {
      if (a == 0 || b == 0) continue;
      double p, pe;
      twoProduct(sign * a, b, p, pe);
      e.add(pe);
      e.add(p);
    }
}

}  // namespace

double crossOfDifferences(double p0x, double p0y, double p1x, double p1y, double q0x, double q0y, double q1x, double q1y) {
  double ux, uxl, uy, uyl, vx, vxl, vy, vyl;
  twoSum(p1x, -p0x, ux, uxl);
  twoSum(p1y, -p0y, uy, uyl);
  twoSum(q1x, -q0x, vx, vxl);
  twoSum(q1y, -q0y, vy, vyl);
  Expansion e;
  addProduct(e, ux, uxl, vy, vyl, 1);
  addProduct(e, uy, uyl, vx, vxl, -1);
  return e.value();
}

double planeValue(const Vec3& n, const Vec3& x, const Vec3& v) {
  // Each difference and product is within u of its value, the sum of three within 2u more: the double
  // result is within (4u + O(u²)) Σ|n_i (v_i − x_i)| of the exact one; 8u is a safe bound. Beyond
  // kRelative × that bound the double value is kept (relative error below 1/kRelative).
  constexpr double kRelative = 0x1.0p26;
  const double d0 = v.x - x.x, d1 = v.y - x.y, d2 = v.z - x.z;
  const double value = n.x * d0 + n.y * d1 + n.z * d2;
  const double bound = 8 * kUnit * (std::fabs(n.x * d0) + std::fabs(n.y * d1) + std::fabs(n.z * d2));
  if (std::fabs(value) > kRelative * bound) return value;
  return exactPlaneValue(n, x, v);
}

int planeSide(const Vec3& n, const Vec3& x, const Vec3& v) {
  const double value = planeValue(n, x, v);
  return (value > 0) - (value < 0);
}

}  // namespace penumbra
