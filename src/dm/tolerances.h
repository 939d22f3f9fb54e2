#pragma once
/// Named tolerances of the discontinuity mesh (docs/dm.md explains each). They only decide what is
/// *kept*: every one of them errs on the side of keeping a discontinuity piece (over-splitting a face),
/// never of dropping one. Lengths are relative to the scene's bounding-box diagonal.

namespace penumbra::dm::tol {

/// A point is on a plane / a line when it is within kTouch × diagonal of it: an input vertex on an input
/// polygon's plane or the light's, a blocker that only touches a critical line at a generator (a polygon
/// incident to the pencil's centre, or collinear with the generator edge) is not an obstruction. The
/// points and planes so compared are the scene's own or constructed from them in one step (a plane
/// through a vertex and an edge, a segment cut by a plane), whose rounding is ~1e-16 × diagonal; the
/// exact oracle takes the same decisions on the same doubles with no tolerance, so kTouch is kept a
/// thousand times above that rounding and no more: a polygon 1e-12 × diagonal into the light crosses it,
/// as the oracle sees it. It was 1e-9 until the stress corpus showed it merging real configurations
/// (seeds 0–199: 62 scenes failing the check at 1e-9, 55 at 1e-13, 56 at 1e-15).
inline constexpr double kTouch = 1e-13;

/// kTouch for the EEE surfaces (eee.cpp): their points come from line–line constructions and bisection
/// along a chord (docs/dm.md, "EEE"), each step adding rounding, so a point on an EEE line may be ~1e-12
/// × diagonal off the blockers it touches; 1e-13 there breaks the shipped scenes' checks (desk_chair,
/// books, eee_test lose pieces of EEE curves).
inline constexpr double kEeeTouch = 1e-9;

/// Obstructed angular intervals of a pencil of critical lines are shrunk by this many radians at both
/// ends before they are removed (conservative: a piece kept by at most ~1e-10 × distance past an
/// obstruction is a dangling end in the arrangement, it splits nothing).
inline constexpr double kAngleMargin = 1e-10;

/// Trace end points closer than kWeld × diagonal are merged (the same doubles), and an end point that
/// close to another segment is inserted into it (T-junction). 10× above kAngleMargin × scene size.
inline constexpr double kWeld = 1e-9;

/// EEE conics are traced as polylines whose chord error (largest distance between the conic and the
/// chord, measured on the receiver) is below kEeeChord × diagonal (6 µm in the 6 m rooms). Points closer than that to an EEE
/// polyline are the only ones the completeness check may excuse.
inline constexpr double kEeeChord = 1e-6;

}  // namespace penumbra::dm::tol
