#pragma once
/// Named tolerances of the discontinuity mesh (docs/dm.md explains each). They only decide what is
/// *kept*: every one of them errs on the side of keeping a discontinuity piece (over-splitting a face),
/// never of dropping one. Lengths are relative to the scene's bounding-box diagonal.

namespace penumbra::dm::tol {

/// A point is on a plane / a line when it is within kTouch × diagonal of it: a blocker that only touches
/// a critical line at a generator (a polygon incident to the pencil's centre, or collinear with the
/// generator edge) is not an obstruction. Far above the rounding of plane/segment intersections (1e-16).
inline constexpr double kTouch = 1e-9;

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
