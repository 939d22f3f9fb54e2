#pragma once
/// The discontinuity mesh of one receiver in its 2D frame: a CGAL Arrangement_2 (segment traits on the
/// exact kernel, consolidated curve data carrying the generator ids of every segment) of the receiver's
/// boundary and all trace segments; its faces, triangulated (constrained Delaunay), are the DM faces.
/// CGAL lives in arrangement.cpp only.
#include <array>
#include <vector>

#include "geometry/vec2.h"

namespace penumbra {

struct DmSegment2 {
  Vec2 a, b;
  int generator = -1;  ///< -1: the receiver's boundary
};

/// One face: its triangles (double, from the exact triangulation), exact area converted to double, and
/// a point strictly inside (of the triangles' centroids and the midpoints of the edges inside the face,
/// the one farthest from the face's boundary).
struct DmFace2 {
  std::vector<std::array<Vec2, 3>> triangles;
  double area = 0;
  Vec2 interior{};
};

struct DmEdge2 {
  Vec2 a, b;
  std::vector<int> generators;  ///< every generator whose segment covers this edge (-1: boundary)
};

struct ReceiverArrangement {
  std::vector<DmFace2> faces;
  std::vector<DmEdge2> edges;
  int vertices = 0;
  int inputSegments = 0;   ///< after welding, splitting at T-junctions and removing duplicates
  int weldedPoints = 0;    ///< end points moved by the weld
  int tJunctions = 0;      ///< end points inserted into another segment
  int droppedAlongBoundary = 0;  ///< traces lying along the boundary (within the weld), redundant
  int closedGaps = 0;            ///< pairs of dangling trace ends within `close` joined by a piece
  int droppedNonFinite = 0;      ///< segments with a NaN or infinite end point (a bug upstream; never
                                 ///< given to the exact kernel)
};

/// Builds the arrangement of the convex `boundary` (2D, either orientation) and `segments`. End points
/// closer than `weld` are merged (the same doubles), end points closer than `weld` to another segment
/// are inserted into it; exactly collinear overlapping segments are merged into elementary pieces carrying
/// all their generator ids, then everything is inserted at once (a sweep). Two dangling end points (each
/// ending one piece only) closer than `close` to each other, and each the other's nearest, are joined. Faces outside the boundary (slivers of segments overshooting it by
/// rounding) are dropped. Not thread-safe with respect to itself; separate calls may run concurrently.
ReceiverArrangement buildReceiverArrangement(const std::vector<Vec2>& boundary,
                                             std::vector<DmSegment2> segments, double weld, double close = 0);

}  // namespace penumbra
