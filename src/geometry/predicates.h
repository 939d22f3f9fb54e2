#pragma once
/// Filtered exact predicates on double input (issue 11, docs/numerics.md "Exact decisions"): each
/// answers with the sign, or the value rounded once, of an expression evaluated exactly on its double
/// arguments. A double evaluation with a forward error bound answers when its result is farther from
/// zero than the bound; otherwise the expression is evaluated exactly by error-free transformations
/// (two-sum, two-product with fma) into a floating-point expansion (Shewchuk 1997), whose largest
/// component has the exact sign. No tolerance enters: a point 1e-300 off a plane is off it.
#include "geometry/vec3.h"

namespace penumbra {

/// n·(v − x) evaluated exactly: the sign is exact (0 only when the exact value is 0), and the value
/// has a relative error below 2^−26 (a few ulps where the double evaluation cancels). Use it for the side of a point with respect to
/// the plane through x with normal n when points lie on or near that plane by construction (a light's
/// vertex on a receiver's plane, a wall's top in the light's plane).
double planeValue(const Vec3& n, const Vec3& x, const Vec3& v);

/// The sign of planeValue: −1, 0 or +1.
int planeSide(const Vec3& n, const Vec3& x, const Vec3& v);

/// (p1 − p0) × (q1 − q0) of 2D points (x, y), evaluated exactly and rounded once (a few ulps; exactly 0
/// only when the exact value is 0). Two nearly parallel segments' crossing parameters are ratios of such
/// values: (c − a) × (d − c) / (b − a) × (d − c) on [a, b].
double crossOfDifferences(double p0x, double p0y, double p1x, double p1y, double q0x, double q0y, double q1x, double q1y);

}  // namespace penumbra
