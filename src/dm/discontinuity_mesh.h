#pragma once
/// The complete discontinuity mesh of every receiver with respect to every light of a scene, with a
/// backprojection in every face (ARCHITECTURE §4.2, §5), and the SourceVisibility it gives (`--visibility
/// bp`): exact visible source and form factor at any point of a meshed receiver, without visibility
/// computation.
///
/// Build pipeline per light: computeEvents (dm/events.h: VE, EV, non-source EV, EEE traces clipped by 1D
/// visibility) → per receiver, buildReceiverArrangement (dm/arrangement.h: CGAL arrangement, faces) → per
/// face, the oracle's labelled structure at an interior point, compiled into a Backprojection.
#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dm/arrangement.h"
#include "dm/backprojection.h"
#include "dm/events.h"
#include "geometry/vec2.h"
#include "scene/scene.h"
#include "visibility/exact_visibility.h"
#include "visibility/source_visibility.h"

namespace penumbra {

struct DmOptions {
  bool eee = true;  ///< trace EEE surfaces
  bool parallel = true;  ///< receivers in parallel (TBB); results do not depend on it
  /// Faces of one receiver sharing an edge and labelled with the same structure are one face, and the
  /// edges between them are dropped (docs/dm.md, "Faces of equal structure merged"): the mesh holds the
  /// regions the visibility structure requires, no more. false keeps the arrangement's faces (tests).
  bool mergeEqualStructures = true;
};

/// Shade class of a face (for drawings): the light wholly visible, partly, or not at all.
enum class DmShade : uint8_t { kLit, kPenumbra, kUmbra };

struct DmFace {
  std::vector<std::array<Vec2, 3>> triangles;  ///< in the receiver's 2D frame
  double area = 0;                                              ///< scene units² (3D)
  Vec3 interior;                                                ///< strictly inside, on the receiver
  Backprojection backprojection;
  DmShade shade = DmShade::kLit;
  double visibleFraction = 1;  ///< at `interior`
  /// Thinner than the weld tolerance everywhere (every triangle's height below tol::kWeld × diagonal): a
  /// gap between trace end points that should coincide; point location gives it only the points that no
  /// other face has
  bool sliver = false;
  /// Faces merged into this one (mergeEqualStructures), as the end of each one's run of triangles, in
  /// order; empty when the face is one arrangement face. The completeness check samples each part as the
  /// face it was.
  std::vector<int> parts;
};

/// A triangle edge of a receiver's faces, its end points in lexicographic order (the key under which
/// the triangulations of two faces meet along their common arrangement edge, with the same doubles).
using DmTriangleEdge = std::pair<Vec2, Vec2>;
DmTriangleEdge dmTriangleEdge(Vec2 a, Vec2 b);
/// The faces on each side of every triangle edge of `faces` (a face's own inner diagonals list it twice).
std::map<DmTriangleEdge, std::vector<int>> facesAlongTriangleEdges(const std::vector<DmFace>& faces);
/// Both faces labelled (a backprojection) with the same structure (sameStructure).
bool sameLabelledStructure(const DmFace& a, const DmFace& b);

struct DmReceiver {
  int polygon = -1;
  AxisFrame frame;  ///< the 2D frame: the normal's dominant coordinate dropped, unoriented (a mirror for half the normals)
  Vec3 normal;
  double offset = 0;
  std::vector<DmFace> faces;
  std::vector<DmEdge2> edges;  ///< arrangement edges, generator ids into DmLight::events.generators
  int segments = 0;            ///< trace segments fed to the arrangement (after welding)
  int droppedNonFinite = 0;    ///< trace segments with a non-finite end point (dropped; a bug upstream)
  int closedGaps = 0;          ///< pairs of dangling trace ends (or an end and a piece) joined (arrangement.h)
  int droppedOutside = 0;      ///< trace segments wholly outside the receiver (clipping drops them)
  int mergedFaces = 0;         ///< arrangement faces merged into a neighbour of the same structure
  int droppedEdges = 0;        ///< arrangement edges between faces of the same structure (dropped)
  int vertices = 0;
  bool straddles = false;  ///< the receiver's plane cuts the light
  // Point location: a uniform grid over the faces' triangles
  Vec2 gridLo{}, gridCell{};
  int gridW = 0, gridH = 0;
  std::vector<std::vector<std::pair<int, int>>> grid;  ///< per cell: (face, triangle)
  std::vector<Vec2> boundary;  ///< the receiver polygon in the 2D frame
  double boundaryTolerance = 0;                 ///< tol::kWeld × diagonal

  Vec2 to2D(const Vec3& p) const { return frame(p); }
  Vec3 to3D(const Vec2& q) const { return frame.lift(q, normal, offset); }
  /// The face containing 2D point q (−1 when none within rounding). O(triangles per grid cell).
  int locate(const Vec2& q) const;
  /// True when q is within boundaryTolerance of the receiver polygon's boundary (2D distance).
  bool nearBoundary(const Vec2& q) const;
};

struct DmLight {
  int light = -1;
  EventSet events;
  std::vector<DmReceiver> receivers;
  std::vector<int> receiverOf;  ///< per scene polygon: index into receivers, or −1
  /// The type of an edge's first non-boundary generator (kBoundary when it has none).
  DmEventType edgeType(const DmEdge2& e) const {
    for (int g : e.generators)
      if (g >= 0) return events.generators[g].type;
    return DmEventType::kBoundary;
  }
};

struct DmTimings {
  /// seconds (wall clock); the phases summed over the lights, which are built in parallel (their sum
  /// may exceed `total`)
  double events = 0, arrangements = 0, backprojections = 0, merge = 0, total = 0;
};

/// One DM edge in 3D, for drawings over camera images.
struct DmEdge3 {
  Vec3 a, b;
  DmEventType type = DmEventType::kBoundary;  ///< the first non-boundary generator's type
  int light = -1, receiver = -1;              ///< Scene::polygons indices
};

class DiscontinuityMesh : public SourceVisibility {
 public:
  /// Builds the DM of every receiver for every light of `scene` (Scene::lights). `scene` and `oracle`
  /// must outlive this object; the oracle labels the faces and answers off-mesh queries.
  DiscontinuityMesh(const Scene& scene, const ExactVisibility& oracle, const DmOptions& options = {});
  ~DiscontinuityMesh() override;

  /// The backprojection of the face of `receiver` containing x, evaluated at x: exact form factor,
  /// unoccluded form factor, visible fraction. Points off the mesh (receiver −1 or not meshed for this
  /// light, light not in Scene::lights, x in no face, a face whose structure the oracle could not label)
  /// go to the oracle and are counted (fallbacks()).
  /// So do points within the weld tolerance of the receiver's boundary (boundaryQueries()), where the
  /// receiver meets the polygons around it: contacts are closed only to rounding (the desk_chair
  /// backrest's ends lie on the chair posts' faces, and the OBJ parser's doubles put its corners 7.5e-17
  /// inside a post), so the discontinuities there are below the weld tolerance, merged into the
  /// boundary, and the face a boundary point falls in cannot tell which side of them the point is on
  /// (F = 0.029 against the oracle's exact 0 at those corners); the oracle can. The solver asks there at
  /// leaf vertices and element corners on polygon edges (3 % of its queries on desk_chair: 6 740 of
  /// 220 641, but on the oracle's slow paths: QT/BP's solver time 0.65 → 1.5 s).
  /// Thread-safe. Cost: point location + O(structure size).
  SourceSample evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const override;
  bool exact() const override { return true; }

  /// The face of `receiver` containing x for `light` (nullptr when off the mesh).
  const DmFace* locate(const Vec3& x, int receiver, int light) const;

  const Scene& scene() const { return m_scene; }
  const ExactVisibility& oracle() const { return m_oracle; }
  const std::vector<DmLight>& lights() const { return m_lights; }
  const DmTimings& timings() const { return m_timings; }
  uint64_t fallbacks() const { return m_fallbacks.load(std::memory_order_relaxed); }
  uint64_t boundaryQueries() const { return m_boundaryQueries.load(std::memory_order_relaxed); }
  /// Queries whose backprojected form factor broke 0 ≤ F ≤ F_unoccluded (beyond kFormFactorSlack) and
  /// went to the oracle: a face whose structure does not hold everywhere in it.
  uint64_t inconsistentQueries() const { return m_inconsistent.load(std::memory_order_relaxed); }
  size_t faceCount() const;

  /// Every DM edge (boundary edges included when `withBoundary`) in 3D.
  std::vector<DmEdge3> edges3D(bool withBoundary = false) const;

 private:
  const Scene& m_scene;
  const ExactVisibility& m_oracle;
  DmOptions m_options;
  std::vector<DmLight> m_lights;
  std::vector<int> m_lightIndex;  ///< per scene polygon: index into m_lights or −1
  DmTimings m_timings;
  mutable std::atomic<uint64_t> m_fallbacks{0};
  mutable std::atomic<uint64_t> m_boundaryQueries{0};
  mutable std::atomic<uint64_t> m_inconsistent{0};
};

}  // namespace penumbra
