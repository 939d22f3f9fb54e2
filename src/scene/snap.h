#pragma once
/// Coordinate snapping on load (snap.cpp; docs/decisions.md): near-coincident vertex coordinates made
/// equal, axis by axis.
#include <vector>

#include "scene/scene.h"

namespace penumbra::detail {

struct SnapReport {
  double distance = 0;       ///< the snap distance used (scene units): relative × the bounding-box diagonal
  int movedVertices = 0;     ///< vertices that moved (each by at most a few × distance)
  double largestMove = 0;    ///< the largest vertex move (scene units)
  int snappedPolygons = 0;   ///< polygons with a moved vertex
  int keptPolygons = 0;      ///< polygons left as given: snapping would have bent, shrunk or turned them
  int ambiguousRuns = 0;     ///< runs of nearly equal coordinates longer than 4 × distance, left as given
  int firstLine = 0;         ///< source line of the first snapped polygon (0 if none or unknown)
};

/// Along each axis, sorts every vertex coordinate and makes each run of coordinates closer than
/// `relative` × the bounding-box diagonal to their neighbours equal to the value most of them have
/// (ties: the smallest magnitude). Runs wider than 4 snap distances are left alone. A polygon that
/// would stop being planar (beyond its input deviation + 1e-15 × its diameter), lose half its area or
/// turn its normal over keeps its input coordinates. Normals and areas of moved polygons are recomputed.
/// relative <= 0 does nothing.
SnapReport snapCoordinates(std::vector<Polygon>& polygons, double relative);

}  // namespace penumbra::detail
