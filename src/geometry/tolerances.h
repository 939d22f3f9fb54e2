#pragma once
/// Every named tolerance of the code base (docs/numerics.md explains each). Algorithm code never uses a
/// raw epsilon; it names one of these.

namespace penumbra::tol {

/// A face is planar when every vertex lies within kPlanarity × (face diameter) of its best-fit plane.
/// 1e-6 relative is far above double rounding of typical modelling coordinates (1e-16 relative) and far
/// below anything visible; the Cornell box's red wall (3.2 mm over 559 mm, 5.7e-3) is rejected.
inline constexpr double kPlanarity = 1e-6;

/// A face has zero area when area < kDegenerateArea × diameter²: slivers this thin carry no light and
/// make normals meaningless.
inline constexpr double kDegenerateArea = 1e-10;

/// Coordinate snapping on load (scene/snap.cpp, docs/decisions.md): along each axis, vertex coordinates
/// closer than kSnap × (scene bounding box diagonal) to each other are made equal, so that contacts a
/// model meant (a box on the floor, a light flush with the ceiling, faces meeting at an edge) are exact
/// coincidences and not gaps or overlaps of 1e-12…1e-7 that the discontinuity mesh cannot resolve against
/// the exact oracle (issue 11: stress seeds with such noise failed the check 36–81 % of the time, the
/// same scenes snapped ~0 %). 1e-6 is 6 µm in a 6 m room: a hundred times below the 0.1 mm that modelling
/// tools merge vertices at, and far below anything a lighting result can show. `--snap 0` turns it off.
inline constexpr double kSnap = 1e-6;

/// Ray offsets: a shadow ray between two surface points starts and stops kRayEpsilon × (scene bounding
/// box diagonal) away from its ends, on top of ignoring the two polygons themselves.
inline constexpr double kRayEpsilon = 1e-7;


/// Float margin of shadow segments, relative to the largest coordinate magnitude of the scene: 64 float
/// ulps. Embree rounds the end points to float (½ ulp each) and evaluates hit distances in float, so a
/// polygon touching an end point (a box standing on the floor, a light set into the ceiling) is crossed
/// within a few ulps of that end, divided by the sine of the angle between segment and polygon.
/// tol::kRayEpsilon × diagonal (1e-7) is only 1–2 ulps of the coordinates and reports about a third of
/// such segments occluded (tests/raycast: PolygonTouchingEndPointDoesNotOcclude); 64 ulps measured clean
/// down to ~0.6° between segment and touching polygon.
inline constexpr double kRayFloatMargin = 64 * 0x1.0p-24;

}  // namespace penumbra::tol
