#pragma once
/// Internals shared by events.cpp and eee.cpp: per-light geometry and the pencil of critical lines. The
/// free functions and Pencil are defined in light_geometry.cpp, LightContext in events.cpp (which calls
/// eee.cpp's traceEeeEvents; eee.cpp uses only light_geometry.cpp and LightContext's data: no cycle).
#include <array>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "dm/culling.h"
#include "dm/events.h"
#include "geometry/plane.h"

namespace penumbra::dm {

/// Sorted disjoint closed intervals of angles.
using Intervals = std::vector<std::pair<double, double>>;
Intervals intersect(const Intervals& a, const Intervals& b);
/// Removes the open interval (lo, hi) from a.
void subtractOpen(Intervals& a, double lo, double hi);

/// The lines through c in the plane spanned by unit e0, e1; a line is its undirected angle φ ∈
/// (−π/2, π/2] from e0.
struct Pencil {
  Vec3 c, e0, e1;
  double touch = 0;
  /// Lines through c meeting segment [A, B]. Empty when [A, B] is (within touch) a point or on a line
  /// through c (it then meets the other lines at most at c).
  Intervals seen(const Vec3& A, const Vec3& B) const;
  double angle(const Vec3& q) const;
};

/// The segment where a convex polygon meets a plane (A = B when it touches at one vertex); false when
/// it misses or lies in the plane (within tol). `crosses` (optional): the polygon has vertices strictly
/// on both sides (otherwise it only touches the plane along its boundary).
bool cutPolygon(const std::vector<Vec3>& v, const Plane& plane, double tol, Vec3& A, Vec3& B,
                bool* crosses = nullptr);
/// Keeps the part of [A, B] with plane.value ≥ −tol; false when nothing remains.
bool clipSegment(Vec3& A, Vec3& B, const Plane& plane, double tol);
double distanceToLine(const Vec3& p, const Vec3& a, const Vec3& b);
/// The distance between the segments [a, b] and [c, d] (their closest points, each clamped to its segment).
double segmentDistance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct Occluder {
  int polygon = -1;
  std::vector<Vec3> vertices;
  Plane plane;
  Bounds3 box;
};

struct Receiver {
  int polygon = -1;
  Plane plane;
  std::vector<Vec3> front;   ///< the receiver clipped to the light's front half-space
  std::vector<Vec3> sPrime;  ///< the light clipped to the receiver's front half-space
  bool straddles = false;    ///< the light has vertices behind the receiver's plane
};

/// The sides of a receiver's front part (convex, in its plane) as planes with unit normals pointing
/// inside: a point p is inside when every side's value(p) ≥ 0.
std::vector<Plane> frontSides(const Receiver& rc);

struct Edge {
  int a = -1, b = -1;            ///< canonical vertex ids
  std::vector<int> occluders;    ///< occluders having this edge
  bool potential = true;         ///< may be a silhouette edge as seen from some point of the light
};

struct Blocker {
  int occluder = -1;
  Vec3 a, b;  ///< the occluder's cut with a pencil plane, clipped to the light's front half-space
  int edgeA = -1, edgeB = -1;  ///< canonical edges crossing the plane at a, b (−1: a vertex or a clip)
};

/// Per-light geometry.
struct LightContext {
  LightContext(const Scene& scene, int light);

  const Scene& scene;
  int light;
  std::vector<Vec3> lightVertices;
  Plane lightPlane;  ///< normal on the emitting side
  double scale = 1;  ///< scene diagonal
  double touch = 0;     ///< tol::kTouch × scale
  double eeeTouch = 0;  ///< tol::kEeeTouch × scale (EEE surfaces)
  std::vector<Occluder> occluders;
  std::vector<Receiver> receivers;
  std::vector<int> receiverOfPolygon;  ///< per scene polygon: its index in `receivers`, or −1
  /// Per receiver: the other receivers in its plane facing the same way (every vertex within `touch` of
  /// it, as the oracle's in-plane test decides), which may overlap it (a panel modelled twice, a split
  /// wall, coordinates snapped equal). A line reaching one of them in the overlap reaches all of them.
  std::vector<std::vector<int>> coplanarReceivers;
  std::vector<Vec3> vertices;  ///< canonical occluder vertices
  std::vector<Edge> edges;
  std::vector<std::vector<int>> vertexEdges;
  /// Potential edges lying in the light's plane (both ends within `touch`): they bound the visible part
  /// of the light as its own edges do
  std::vector<int> edgesInLightPlane;
  std::vector<bool> vertexPotential;
  /// per occluder, per edge of Occluder::vertices (the polygon clipped to the light's front, whose edges
  /// are numbered on their own): canonical edge id
  std::vector<std::vector<int>> occluderEdges;
  /// EEE candidate triples tagged while tracing planar pencils (sorted; a light edge i is −1 − i), each
  /// with the seed lines (point, direction) that tagged it (at most kMaxSeeds)
  static constexpr size_t kMaxSeeds = 8;
  mutable std::map<std::array<int, 3>, std::vector<std::pair<Vec3, Vec3>>> eeeTags;

  /// Every EEE triple traced, with its number of chords (diagnostics)
  mutable std::map<std::array<int, 3>, int> eeeTraced;

  /// Spatial culling (dm/culling.h; built by buildCulling, in culling.cpp): boxes of the occluders
  /// (Occluder::vertices), of the regions where a point on an occluder's plane is inside it to eeeTouch
  /// (EeeSurface::at's test: the polygon with its edges moved out by eeeTouch), of the receivers' front
  /// parts, of the canonical edges and vertices. Queries take `cullPad` on top of their tolerance: a
  /// margin for the rounding of the points the exact tests compute (1e-9 × diagonal, far above it).
  BoxTree occluderTree, occluderHitTree, receiverTree, edgeTree, vertexTree;
  double cullPad = 0;
  void buildCulling();
  /// Trees that return every item (DmEventOptions::cull false)
  void disableCulling();

  /// The part of polygon v in front of the light's plane (vertices within `touch` of it kept as they
  /// are), as the light sees it; v itself when nothing is behind.
  std::vector<Vec3> clipToLightFront(const std::vector<Vec3>& v) const;
  void blockersInPlane(const Plane& pi, std::vector<Blocker>& out) const;
  int tracePencil(const Vec3& c, bool centreOnLight, const Vec3& g0, const Vec3& g1, const Vec3* sigma,
                  DmGenerator gen, EventSet& out, std::vector<Blocker>& blockers) const;
  void tagUnobstructedCrossings(const Pencil& pencil, const Plane& pi, const Intervals& base, const Vec3& g0,
                                const Vec3& g1, DmGenerator gen, std::vector<Blocker>& blockers, bool haveBlockers) const;
  void tagCrossing(DmGenerator gen, int e2, const Vec3& c, const Vec3& q) const;
};

/// computeEvents on a context built by the caller (diagnostics: the context keeps the EEE tags).
EventSet computeEvents(const LightContext& ctx, const DmEventOptions& options);

}  // namespace penumbra::dm
