#pragma once
/// The completeness check of the discontinuity mesh (ARCHITECTURE §4.2): in every face, K random points
/// strictly inside; the oracle's labelled structure at each must equal the face's (sameStructure). A
/// missing event shows up as a mismatch.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dm/discontinuity_mesh.h"
#include "geometry/tolerances.h"

namespace penumbra {

// Its tolerances (kLabelOnlyTolerance, kEdgeOnFormFactor) are in geometry/tolerances.h.

struct DmCheckOptions {
  int samplesPerFace = 16;  ///< K
  uint64_t seed = 1;
  int maxReported = 20;     ///< mismatching faces listed in detail
};

struct DmCheckMismatch {
  int light = -1, receiver = -1, face = -1;  ///< Scene polygon ids; face index in DmReceiver::faces
  double area = 0;
  Vec3 point;
  std::string expected, found;  ///< the face's structure / the oracle's at `point` (outer loops' labels)
  double formFactorFace = 0, formFactorOracle = 0, unoccluded = 0;  ///< at `point`
  bool formFactorWrong = false;  ///< |F_face − F_oracle| > kLabelOnlyTolerance × F_unoccluded
  double edgeDistance = 0;       ///< to the nearest DM edge of the receiver / (scene diagonal)
};

struct DmCheckResult {
  uint64_t faces = 0, points = 0;
  uint64_t mismatchedPoints = 0, mismatchedFaces = 0;
  /// Mismatching points split by what the face's backprojection answers there: a form factor that differs
  /// from the oracle's by more than kLabelOnlyTolerance × F_unoccluded (a real error: a missing or wrong
  /// event), or the same form factor under other labels (the same region named differently, or a
  /// difference of measure zero). Both are failures; the report says which.
  uint64_t formFactorWrongPoints = 0, labelOnlyPoints = 0;
  /// Mismatching points within the DM's resolution (tol::kWeld × diagonal) of one of the receiver's DM
  /// edges: the weld moves trace end points by up to that much, so a discontinuity is only placed to
  /// within it. Failures too, counted apart (the rest are missing or misplaced events).
  uint64_t withinResolutionPoints = 0;
  /// The largest |F_face − F_oracle| / F_unoccluded over the mismatching points
  double maxMismatchFormFactorDiff = 0;
  uint64_t excusedPoints = 0;          ///< mismatches within the EEE chord tolerance of an EEE polyline
  double mismatchedArea = 0, totalArea = 0;
  /// max |F_bp − F_oracle| / F_oracle over the points where the structures agree and F_oracle ≥ 1e-6
  /// F_unoccluded (below that, Lambert's terms, of size F_unoccluded, cancel: the difference is their
  /// rounding, reported by the next figure)
  double maxRelativeFormFactorDiff = 0;
  /// max |F_bp − F_oracle| / F_unoccluded over the same points and the horizon-equivalent ones
  double maxFormFactorDiffOfUnoccluded = 0;
  Vec3 maxDiffPoint;
  int maxDiffReceiver = -1, maxDiffFace = -1;
  /// Faces thinner than the weld tolerance everywhere (every triangle's height below tol::kWeld ×
  /// diagonal): below the resolution of the double trace end points; counted, not sampled.
  uint64_t sliverFaces = 0;
  /// Points whose structures differ only in naming the horizon line: an occluder edge lying in the
  /// receiver's plane projects onto the horizon, and the oracle names a vertex on that line by either,
  /// depending on rounding (receivers whose plane cuts the light only). Same region, same form factor.
  uint64_t horizonEquivalentPoints = 0;
  /// Points whose structures differ only in naming collinear occluder edges (two edges on one 3D line,
  /// such as the pieces of a receiver split along contact footprints: collinearEquivalent in check.cpp).
  /// Same region, same form factor (checked to kLabelOnlyTolerance); counted apart, not as mismatches.
  uint64_t collinearEquivalentPoints = 0;
  /// Points that see the light edge-on: the oracle's unoccluded form factor and the face's form factor
  /// are both zero to rounding (below kEdgeOnFormFactor), so whatever the two structures say, no light
  /// of any measure reaches the point (a receiver 1e-11 below a flush light and parallel to it). Counted
  /// apart, like the horizon-equivalent points, not as mismatches.
  uint64_t edgeOnPoints = 0;
  double sliverArea = 0;
  /// Output size against what the visibility structure requires (issue 11, item 5): faces sharing an
  /// edge whose backprojections have the same structure are one region of constant structure split
  /// where nothing changes. `structuralRegions` counts the maximal connected unions of such faces over
  /// every receiver (slivers included as faces of their own); faces − structuralRegions is the number of
  /// faces a merge would save, and faces / structuralRegions the mesh's over-splitting factor (1: the
  /// mesh holds exactly what the structure requires). Computed from the faces, no oracle query.
  uint64_t structuralRegions = 0;
  /// DM edges between two faces of the same structure, by the type of the event that made them (the
  /// lowest DmEventType among the edge's generators; an edge of several kinds counts once): the pieces
  /// that split nothing, i.e. where the over-splitting comes from.
  std::array<uint64_t, kDmEventTypes> superfluousEdges{};
  double overSplitting() const { return structuralRegions > 0 ? double(faces) / double(structuralRegions) : 1.0; }
  std::vector<DmCheckMismatch> mismatches;
  double seconds = 0;
  bool passed() const { return mismatchedPoints == 0; }
  double mismatchedAreaFraction() const { return totalArea > 0 ? mismatchedArea / totalArea : 0; }
};

/// Runs the check over every face of every receiver and light (in parallel; deterministic for a seed:
/// the points of face f of receiver r come from mixSeed(seed, light, r, f)).
DmCheckResult checkDiscontinuityMesh(const DiscontinuityMesh& dm, const DmCheckOptions& options = {});

/// Readable outer-loop labels of a structure, for reports.
std::string structureString(const VisibleSource& s);

}  // namespace penumbra
