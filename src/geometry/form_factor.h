#pragma once
/// Point-to-polygon form factors by Lambert's contour formula, and the half-space clipping that must
/// precede it when a polygon reaches behind the receiving point's tangent plane.
///
/// Sign convention (all functions here): a loop that appears **counter-clockwise as seen from x** gives
/// a positive value. A scene polygon facing x (x on the side its normal points to) is listed
/// counter-clockwise about its own normal (scene.h), so a light facing x gives a positive value as is;
/// a hole inside it, listed clockwise about the light's normal, gives a negative one. Written with the
/// receiver's normal n this is F = (1/2π) Σ_i γ_i n·(R_{i+1} × R_i)/|R_i × R_{i+1}|: the loop turns
/// clockwise about n (ARCHITECTURE §4.3 writes the same formula with R_i × R_{i+1}, i.e. for loops
/// counter-clockwise about n; we take the opposite sign so that light polygons need no reversal).
#include <span>
#include <vector>

#include "geometry/vec3.h"

namespace penumbra {

/// F(dA_x → P): the form factor from a differential area at x with unit normal n to the polygon `loop`,
/// by Lambert's formula (Sillion & Puech 1994, eq. 3.53; Cohen & Wallace 1993, §4.5):
///   F = (1/2π) Σ_i γ_i n·(R_{i+1} × R_i)/|R_i × R_{i+1}|,  R_i = v_i − x,
///   γ_i = atan2(|R_i × R_{i+1}|, R_i·R_{i+1})  (the angle subtended by edge i at x, in [0, π]).
/// Signed: positive for loops counter-clockwise as seen from x (see the file comment). Edges collinear
/// with x (|R_i × R_{i+1}| = 0) contribute 0. Precondition: the loop lies in the closed half-space
/// n·(v − x) ≥ 0 (otherwise the value is not a form factor: clip first). Loops may be non-convex (the
/// formula integrates the winding number of the loop about each direction). O(loop size).
double pointPolygonFormFactor(const Vec3& x, const Vec3& n, std::span<const Vec3> loop);

/// Sutherland–Hodgman clip of `loop` against the plane through x with normal n (geometry/clip.h), keeping
/// the closed side n·(v − x) ≥ 0, decided exactly (planeValue, geometry/predicates.h). Vertices on the
/// plane are kept; each edge crossing the plane strictly contributes its crossing point, from the exact
/// values. Returns the clipped loop (same orientation, starting at the crossing point entering loop[0]
/// when there is one), empty when fewer than 3 vertices remain. n need not be unit. O(loop size).
std::vector<Vec3> clipToHalfSpace(std::span<const Vec3> loop, const Vec3& x, const Vec3& n);

/// pointPolygonFormFactor of `loop` clipped to the tangent half-space of (x, n): the form factor to the
/// part of the polygon in front of the receiver (0 when the polygon is wholly behind it).
double pointPolygonFormFactorClipped(const Vec3& x, const Vec3& n, std::span<const Vec3> loop);

/// The form factor to a region bounded by several loops: the sum of the signed loop contributions. With
/// the sign convention above, outer boundaries are counter-clockwise as seen from x (about the region's
/// normal when the region faces x) and holes clockwise. Precondition as for pointPolygonFormFactor.
double pointRegionFormFactor(const Vec3& x, const Vec3& n, std::span<const std::vector<Vec3>> loops);

/// pointRegionFormFactor with every loop clipped to the tangent half-space first. Clipping each loop on
/// its own is exact: Sutherland–Hodgman preserves the winding number of every point in front of the
/// plane, and Lambert's formula is an integral of the winding number.
double pointRegionFormFactorClipped(const Vec3& x, const Vec3& n, std::span<const std::vector<Vec3>> loops);

}  // namespace penumbra
