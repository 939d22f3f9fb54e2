#pragma once
/// Critical surfaces of one area light and their traces on the receivers (ARCHITECTURE §5): VE, EV,
/// non-source EV and EEE events, clipped to where their critical lines are unobstructed between the
/// light and the receiver point. Double precision, no CGAL; conservative (tol.h) where unsure.
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/vec3.h"
#include "scene/scene.h"

namespace penumbra {

/// What generated a discontinuity segment.
enum class DmEventType : uint8_t {
  kBoundary,     ///< the receiver's boundary, or where the light's plane cuts the receiver
  kVE,           ///< light vertex + occluder edge
  kEV,           ///< light edge + occluder vertex
  kEVNonSource,  ///< occluder edge + vertex (of another or the same occluder), lines stabbing the light
  kEEE,          ///< three edges (one may be a light edge): a conic arc, traced as a polyline
  kDegenerate,   ///< contact (an occluder edge lying in the receiver's plane: D0)
};
inline constexpr int kDmEventTypes = 6;
const char* toString(DmEventType t);

/// The generators of one critical surface. Occluder features are canonical vertices / edges
/// (EventSet::vertices / edges: unique positions); light features are light vertex / edge indices.
struct DmGenerator {
  DmEventType type = DmEventType::kBoundary;
  int a = -1, b = -1, c = -1;  ///< VE: light vertex, edge; EV: light edge, vertex; EVNS: edge, vertex;
                               ///< EEE: three edges (a light edge is encoded as −1 − index)
};

/// One piece of a trace on a receiver, in 3D on the receiver's plane (double).
struct DmTrace {
  Vec3 a, b;
  int generator = -1;  ///< into EventSet::generators
};

struct DmEventOptions {
  bool eee = true;  ///< trace EEE surfaces (the expensive part)
  /// Spatial culling of the candidates (dm/culling.h); false runs the all-pairs loops, which give the
  /// same events (tests)
  bool cull = true;
};

struct DmEventCounts {
  uint64_t surfaces[kDmEventTypes] = {};  ///< critical surfaces with at least one trace
  uint64_t traces[kDmEventTypes] = {};    ///< trace pieces (an EEE polyline counts its chords)
  uint64_t candidates = 0;                ///< pencils / triples examined after culling
  uint64_t eeeTriples = 0;                ///< EEE candidate triples examined
  /// Seconds per family: planar pencils (VE, EV, non-source EV), coplanar planes, in-plane events, EEE
  double secondsPencils = 0, secondsCoplanar = 0, secondsInPlane = 0, secondsEee = 0;
};

/// Every trace of the light `light` (a Scene::polygons index) on every receiver.
struct EventSet {
  int light = -1;
  std::vector<int> receivers;                 ///< receiving polygons (non-emitters facing the light)
  std::vector<std::vector<DmTrace>> traces;   ///< per receivers[i]
  std::vector<DmGenerator> generators;
  std::vector<Vec3> vertices;                 ///< canonical occluder vertices (unique positions)
  std::vector<std::pair<int, int>> edges;     ///< canonical occluder edges (vertex ids, unordered)
  DmEventCounts counts;
  double eeeChord = 0;  ///< the chord tolerance of EEE polylines, scene units
};

/// Receivers: every non-emitting polygon with part of it in front of the light and part of the light in
/// front of it. Surfaces: VE for every (light vertex, potential silhouette edge), EV for every (light
/// edge, potential silhouette vertex), non-source EV for every (edge, vertex) pair whose plane stabs the
/// light, EEE for the triples tagged while sweeping the planar wedges. Cost ~ O(E·V·(P + R)) plane tests
/// for the planar wedges with cheap rejections, plus the traced EEE triples.
EventSet computeEvents(const Scene& scene, int light, const DmEventOptions& options = {});

}  // namespace penumbra
