#pragma once
/// Every named tolerance of the code base, in one place (docs/numerics.md explains each; issue 11).
/// Algorithm code never uses a raw epsilon: it names one of these, and ctest's `tolerance_lint` fails on a
/// raw literal like 1e-9 in the code of geometry/, dm/, hierarchy/ and visibility/. Each says its unit:
/// "× diagonal" is a length relative to the scene's bounding-box diagonal, "relative" is a ratio to the
/// quantity named, "radians" and "parameter" are absolute (a segment's or surface's parameter in [0, 1]).
/// Tolerances belong to decisions about points *constructed* from the input (a segment cut by a plane, a
/// line through two edges), whose rounding they must cover. Decisions on input coordinates themselves
/// should be exact (geometry/predicates.h); today only some are (which side of the light's plane a
/// receiver is, the light clipped by a receiver's plane, the oracle's S'), and the discontinuity mesh
/// still takes the others with kTouch (issue 11, item 1, open).

namespace penumbra::tol {

// ---------------------------------------------------------------------------------------------------
// Input (scene/)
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


// ---------------------------------------------------------------------------------------------------
// Ray casting (raycast/)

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

// ---------------------------------------------------------------------------------------------------
// Arithmetic guards and iteration controls (not tolerances: they keep a division finite or stop an
// iteration at the resolution of doubles)

/// A floor keeping a division or a grid cell finite when its extent is zero (an empty or one-point set):
/// any positive value far below every real length serves.
inline constexpr double kDivisionFloor = 1e-300;
/// Bisection or Newton on a parameter in [0, 1] stops when the bracket is this wide: ~5 ulps at 1.
inline constexpr double kParameterResolution = 1e-15;
/// A few ulps of a parameter in [0, 1] (ulp(1) = 2.2e-16): the offset to each side of a parameter where
/// a state changes, and the cubic root finder's stopping width relative to max(1, |u|).
inline constexpr double kParameterUlps = 4e-16;
/// The first step of an outward search along a parameter in [0, 1] (below an ulp at 1: doubling, it
/// reaches the first representable neighbour).
inline constexpr double kParameterFirstStep = 1e-16;
/// The largest parameter below 1 that a sample at an area fraction may take (keeps it inside the
/// triangle it was drawn in: 1 − 1e-16 rounds to the double just below 1).
inline constexpr double kBelowOne = 1e-16;
/// A 2D Newton inversion of a bilinear map stops when |Δs| + |Δt| falls below this (parameters in [0, 1]).
inline constexpr double kNewtonStep = 1e-14;

// ---------------------------------------------------------------------------------------------------
// The exact visibility oracle's double-precision filters (visibility/exact_visibility.cpp). They only
// decide what the exact stage sees, never an exact answer: each is many orders of magnitude above the
// rounding error of the test it guards, so a filter never drops a true occluder or fakes an umbra.

/// Shaft cull: a polygon is culled when it lies outside a shaft plane pushed outward by
/// kCullMargin × diagonal. Rounding of the plane tests is ~1e-16 of the scene size.
inline constexpr double kCullMargin = 1e-9;
/// Umbra test: S' must lie inside every edge plane of the occluder's projection, and the projection must
/// be convex, by kUmbraMargin relative to the product of the vectors' lengths in the determinant.
inline constexpr double kUmbraMargin = 1e-10;

// ---------------------------------------------------------------------------------------------------
// The discontinuity mesh (dm/). They only decide what is *kept*: every one of them errs on the side of
// keeping a discontinuity piece (over-splitting a face), never of dropping one.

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

/// The spatial culling of the DM's event generation (dm/culling.h) grows every box it asks about by
/// kDmCullMargin × diagonal beyond the tolerance of the exact test it stands in front of: a margin for the
/// rounding of the points those tests compute (~1e-16 × diagonal), so that culling never drops an item
/// the exact test would keep. Only the cost depends on it.
inline constexpr double kDmCullMargin = 1e-9;
/// A corner whose edges turn back on each other, 1 + cos(turn) below this (a spike thinner than 0.08°),
/// moves its edges' offset corner by margin √(2 / (1 + cos)), over 1 400 margins, with a rounded
/// denominator: the culling then keeps the polygon for every query (dm::grownPolygonBox).
inline constexpr double kDmCullSpike = 1e-6;

/// The oracle's in-plane test (× diagonal): an occluder with every vertex within kInPlane of the
/// receiver's plane through the query point lies in that plane, and blocks nothing: every segment from
/// the point to the light's front part leaves the plane at the point. Without it, two coincident polygons
/// (a panel modelled twice, a table side in the plane of a leg) would shadow each other wholly or not at
/// all by the rounding of their planes, 1e-16 of the scene, switching along the line where the rounded
/// planes cross. It is kTouch, for the DM never makes such a polygon an occluder of the receiver.
inline constexpr double kInPlane = kTouch;

/// kTouch for the EEE surfaces (eee.cpp): their points come from line–line constructions and bisection
/// along a chord (docs/dm.md, "EEE"), each step adding rounding, so a point on an EEE line may be ~1e-12
/// × diagonal off the blockers it touches; 1e-13 there breaks the shipped scenes' checks (desk_chair,
/// books, eee_test lose pieces of EEE curves).
inline constexpr double kEeeTouch = 1e-9;

/// Obstructed angular intervals of a pencil of critical lines are shrunk by this many radians at both
/// ends before they are removed (conservative: a piece kept by at most ~1e-10 × distance past an
/// obstruction is a dangling end in the arrangement, it splits nothing).
inline constexpr double kAngleMargin = 1e-10;
/// Radians: a blocker's end seen within this of a visible interval of the pencil counts as seen (its
/// angle is computed from a constructed point; 10× kAngleMargin). Also the slack (a parameter along a
/// receiver's cut) by which a receiver segment's reach through an edge pair is widened.
inline constexpr double kAngleSlack = 1e-9;
/// × diagonal: in a critical plane's 2D visibility (events.cpp, visibleAlongChord), a line through two
/// end points that misses a window (the light's chord, an edge every line must meet) by more than this
/// cannot change which points see through the windows, so it is not a cut. Conservative, 100× kAngleMargin
/// × diagonal: a cut kept needlessly costs one validity test and changes nothing.
inline constexpr double kWindowSlack = 1e-8;
/// Radians: a visible interval of a pencil narrower than this is empty (an ulp-wide sliver between two
/// obstructions that touch).
inline constexpr double kEmptyInterval = 1e-15;

/// Trace end points closer than kWeld × diagonal are merged (the same doubles), and an end point that
/// close to another segment is inserted into it (T-junction). 10× above kAngleMargin × scene size.
inline constexpr double kWeld = 1e-9;

/// × diagonal: two dangling trace ends (each ending one piece of the arrangement's input, neither crossing
/// the other's piece) closer than kTraceGap are joined by a piece, and a dangling end that close to another
/// piece is continued through it (dm/arrangement.cpp, closeGaps). Where event curves meet at one point in
/// exact arithmetic (an EEE curve ending where a vertex's EV event and another EEE curve begin), each is
/// computed from its own features, an EEE polyline to kEeeChord, so their ends can miss each other by up
/// to that much, far above kWeld; a face then leaks round the gap and spans both sides of an event
/// (stress seeds 296 and 584, faces of 0.006 and 0.024 % of the receivers wrong). It is kEeeChord: a gap
/// the polylines' own accuracy cannot tell from a junction. Conservative: a join only splits a face.
inline constexpr double kTraceGap = 1e-6;

/// EEE conics are traced as polylines whose chord error (largest distance between the conic and the
/// chord, measured on the receiver) is below kEeeChord × diagonal (6 µm in the 6 m rooms). Points closer
/// than that to an EEE polyline are the only ones the completeness check may excuse.
inline constexpr double kEeeChord = 1e-6;

/// Sine of the angle below which two directions are parallel (× |a| |b| for unnormalised vectors): a
/// critical line parallel to the light's plane, two edges of an EEE triple, two edges crossing in the
/// light's plane, a backprojection vertex on two names of one line. Constructed directions are unit to
/// ~1e-16; 1e-12 leaves four orders for the rounding of the cross product.
inline constexpr double kParallelSine = 1e-12;
/// Cosine below which a critical line is parallel to an occluder's plane (unit vectors): the line
/// misses the plane or lies in it, and the crossing parameter would be ~1/1e-14 of the scene.
inline constexpr double kLinePlaneParallel = 1e-14;
/// EEE cubic: a coefficient (× diagonal, the unit of the cubic's values) below this is zero, the
/// rounding of its evaluation from the three edges.
inline constexpr double kCubicZero = 1e-13;
/// EEE sampling: a sample line's point on an edge is taken with this margin beyond the segment's ends
/// (segment parameter): a sample too many is harmless, one too few may miss a run.
inline constexpr double kSampleMargin = 1e-6;
/// EEE seeds: a traced surface is probed at each seed line's parameter and at these offsets to both
/// sides (parameter, one per two decades from an ulp to 1e-3): the runs of valid lines a seed tags may be
/// as short as ~1e-11 of the parameter (stress seed 56).
inline constexpr double kSeedOffsets[] = {0.0, 1e-15, 1e-13, 1e-11, 1e-9, 1e-7, 1e-5, 1e-3};
/// Two occluder edges of different polygons whose segments come within kNearMeeting × diagonal of each
/// other without sharing a vertex (a box corner or a contact split by noise, 1e-12…1e-3 of the scene in
/// the stress corpus) have the EEE surfaces (light edge, e1, e2) traced whatever the tagging found: those
/// surfaces lie close to the EV plane of the point where the edges nearly meet, where every crossing the
/// pencils' tagging tests is within the noise of that point and may be decided against (stress seeds
/// 316 and 350: such triples with valid runs 0.06 long, never tagged). Exactly meeting edges are the EV
/// events' (degenerateTriple). Costs a triple per light edge and pair; tracing it finds its runs, if any.
inline constexpr double kNearMeeting = 1e-3;
/// EEE diagnostics (× diagonal): edges within this of a critical line are reported as grazed by it.
inline constexpr double kGrazeDistance = 1e-5;
/// A crossing with an edge counts only strictly inside the edge, by this parameter at both ends (the
/// ends are vertices, handled as such).
inline constexpr double kEdgeInterior = 1e-12;
/// A receiver's part in front of the light is meshed when its area is above
/// kNegligibleSourceArea × diagonal² for S' (the light clipped to the receiver's front): a smaller S'
/// sends no light a float can hold.
inline constexpr double kNegligibleSourceArea = 1e-12;
/// A face is lit (not penumbra) when its visible fraction of the light is within this of 1 (relative).
inline constexpr double kLitFraction = 1e-12;
/// Point location: a point is in a triangle when its smallest barycentric coordinate is above −this
/// (relative; a point on a shared edge, rounded, is in one of its two triangles).
inline constexpr double kBarycentricSlack = 1e-9;
/// The smallest extent (× the receiver's own units) of a receiver's 2D box used for point location.
inline constexpr double kMinLocatorExtent = 1e-12;

// ---------------------------------------------------------------------------------------------------
// Form factors and the completeness check (dm/check, dm/discontinuity_mesh)

/// Relative to the unoccluded form factor: below this a mismatching structure gives the same form factor
/// (Lambert's terms, of size F_unoccluded, agree to their rounding, ~1e-12 in the shipped scenes).
inline constexpr double kLabelOnlyTolerance = 1e-9;
/// An absolute form factor below which the light is seen edge-on: Lambert's sum has terms up to 1/4,
/// each rounded to ~1e-17, so a form factor under 1e-15 is zero to rounding (a point 1e-11 off the plane
/// of a light parallel to its receiver: F ~ 1e-22).
inline constexpr double kEdgeOnFormFactor = 1e-15;
/// Relative to F_unoccluded: the rounding of Lambert's terms (each of size F_unoccluded) allowed outside
/// [0, F_unoccluded] before a backprojected answer counts as inconsistent; answers within it are clamped.
inline constexpr double kFormFactorSlack = 1e-9;
/// The check's relative form-factor statistic is taken where F_oracle ≥ this × F_unoccluded (below it,
/// a relative difference measures rounding).
inline constexpr double kRelativeFormFactorFloor = 1e-6;

// ---------------------------------------------------------------------------------------------------
// Element hierarchies (hierarchy/)

/// Relative to a cell's area: children's areas sum to the parent's, and a cell is wholly covered (in
/// umbra or lit), to this (the rounding of a few hundred area sums).
inline constexpr double kAreaSum = 1e-9;
/// Collinearity and vertex matching in a polygon's 2D frame (× the polygon's extent): leaf edges sharing
/// a piece of positive length, corners matched between elements.
inline constexpr double kMeshCollinear = 1e-10;
/// A vertex is a T-vertex of an edge only strictly inside it, by this edge parameter at both ends (more
/// than the matching tolerance: a shared end point is not a T-vertex).
inline constexpr double kTVertexInterior = 1e-9;
/// A point coincides with a vertex for mean-value interpolation when it is within this of it (× the
/// ring's radius).
inline constexpr double kInterpolationCoincide = 1e-12;
/// The DM hierarchy's geometric tolerance, × the square root of the receiver's area: clipping cells
/// against shadow polygons, merging their vertices.
inline constexpr double kCellClip = 1e-12;
/// DM hierarchy: a triangle smaller than this × the root's area is dropped (a sliver of the
/// triangulation with no light to carry).
inline constexpr double kMinTriangleArea = 1e-15;
/// DM hierarchy: two cells' shapes touch when within this × the square root of the cell's area.
inline constexpr double kCellTouch = 1e-9;
/// DM hierarchy: the shade on each side of a mesh edge is sampled this far off its midpoint (× the
/// edge's length).
inline constexpr double kShadeProbe = 1e-7;
/// Contact shadows: a hidden part within this of the whole receiver's area (relative) is all of it.
inline constexpr double kWholeReceiver = 1e-9;

}  // namespace penumbra::tol
