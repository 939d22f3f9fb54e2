#pragma once
/// The angle subtended by an edge at a point, atan2(s, c) for s ≥ 0, without glibc's atan2: Lambert's
/// formula (form_factor.cpp) evaluates it once per edge, and in QT/RT solves of offices glibc's atan2
/// (which keeps the correctly rounded result's slow checks) took a third of all CPU time (docs/results.md,
/// "Scale"). Header-only so that form_factor.cpp inlines it and the test checks it directly.
#include <cmath>
#include <numbers>

namespace penumbra {

/// The two halves of that rational at z = x²: p = z P(z) and q = Q(z), so atan(x) = x + x p/q.
inline void atanRational(double z, double& p, double& q) {
  constexpr double P0 = -8.750608600031904122785e-01, P1 = -1.615753718733365076637e+01,
                   P2 = -7.500855792314704667340e+01, P3 = -1.228866684490136173410e+02,
                   P4 = -6.485021904942025371773e+01;
  constexpr double Q0 = 2.485846490142306297962e+01, Q1 = 1.650270098316988542046e+02,
                   Q2 = 4.328810604912902668951e+02, Q3 = 4.853903996359136964868e+02,
                   Q4 = 1.945506571482613964425e+02;
  p = z * ((((P0 * z + P1) * z + P2) * z + P3) * z + P4);
  q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
}

/// atan(x) for 0 ≤ x ≤ 0.66: Moshier's rational approximation from the Cephes library (atan.c),
/// x + x³ P(x²)/Q(x²) with P of degree 4 and Q of degree 5, relative error below 1e-16 on that range
/// (Cephes' figure; tests/geometry/form_factor_test.cpp measures it against std::atan2).
inline double atanReduced(double x) {
  double p, q;
  atanRational(x * x, p, q);
  return x * (p / q) + x;
}

/// atan2(s, c) for s ≥ 0 (an angle in [0, π]), as Cephes' atan reduces its argument: t = s/|c| in
/// [0, 0.66] directly, above tan(3π/8) by π/2 − atan(1/t), between by π/4 + atan((t−1)/(t+1)); c < 0 by
/// π − atan2(s, −c). Absolute error within a few units in the last place of π (measured maximum 4.4e-16
/// against glibc's atan2 over 4 M random pairs spanning 8 decades of s/c; the test's bound is 1e-15).
/// atan2(0, c) is 0 for c ≥ 0 and π for c < 0, atan2(s, 0) = π/2 for s > 0, as glibc's. The small
/// angles of far edges, the common case, take the first branch: one division and the rational.
inline double subtendedAngle(double s, double c) {
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // lint: literal (π/2 = (double)π/2 + this)
  constexpr double kTan3Pi8 = 2.41421356237309504880;
  const double ac = std::fabs(c);
  double a;
  if (!(ac > 0)) {
    a = s > 0 ? std::numbers::pi / 2 : 0.0;
  } else {
    const double t = s / ac;
    if (t <= 0.66) a = atanReduced(t);
    else if (t > kTan3Pi8) a = std::numbers::pi / 2 - atanReduced(1 / t) + kMoreBits;
    else a = std::numbers::pi / 4 + atanReduced((t - 1) / (t + 1)) + 0.5 * kMoreBits;
  }
  return c < 0 ? std::numbers::pi - a : a;
}

/// γ/s for γ = atan2(s, c), s = √s2 > 0: the factor of Lambert's formula per edge, γ n·(R_i × R_{i+1})/s.
/// Where t = s/c ≤ 0.66 (c > 0: every edge of a polygon that subtends less than 33° at x, the common
/// case) it needs no square root: atan(t)/s = (1 + z P(z)/Q(z))/c with z = t² = s2/c² (atanReduced's
/// rational), two divisions instead of a square root and three. Elsewhere subtendedAngle(√s2, c)/√s2.
/// Agrees with atan2(√s2, c)/√s2 to a few units in the last place (test: 1e-15 relative).
inline double angleOverSine(double s2, double c) {
  if (c > 0 && s2 <= 0.4356 * c * c) {  // 0.4356 = 0.66²
    double p, q;
    atanRational(s2 / (c * c), p, q);
    return (q + p) / (q * c);
  }
  const double s = std::sqrt(s2);
  return subtendedAngle(s, c) / s;
}

}  // namespace penumbra
