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
