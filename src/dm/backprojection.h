#pragma once
/// A backprojection (ARCHITECTURE §4.2): the labelled structure of the visible source, constant over a
/// discontinuity-mesh face, compiled so that the visible source and its exact form factor can be
/// instantiated at any point of the face in time proportional to the structure's size.
#include <cstdint>
#include <optional>
#include <vector>

#include "geometry/vec3.h"
#include "scene/scene.h"
#include "visibility/visible_source.h"

namespace penumbra {

/// The plane n·y = offset of the receiver a backprojection serves (n unit), and a distance tolerance.
struct BackprojectionReceiver {
  Vec3 normal;
  double offset = 0;
  double tolerance = 0;  ///< an edge lies in the plane when both its ends are within this distance
};

class Backprojection {
 public:
  Backprojection() = default;
  /// Compiles `structure` (labelled, VisibleSourceDetail::kLabels) for light polygon `light` of `scene`.
  /// With `receiver`, a source or occluder edge lying in the receiver's plane (typically the receiver's
  /// own boundary edge, named as the edge of a neighbouring polygon) is compiled as the receiver's
  /// plane, as the horizon is: that is the plane through x and the edge at every point x of the
  /// receiver (up to rounding), and it stays defined where x lies on the edge's line (the receiver's
  /// boundary), where the plane through x and the edge does not exist (its normal (a−x)×(b−x)
  /// vanishes: the answer would be lost at boundary vertices).
  Backprojection(const Scene& scene, int light, const VisibleSource& structure,
                 const std::optional<BackprojectionReceiver>& receiver = std::nullopt);

  /// The visible region's loops instantiated at x (with unit normal n): outer loops counter-clockwise
  /// about the light's normal, holes clockwise, in `loops` (cleared first). A vertex between two names
  /// of one line (an occluder edge lying in the tangent plane, and the horizon) has no position from its
  /// label and is left out: it lies on that line between its neighbours.
  void instantiate(const Vec3& x, const Vec3& n, std::vector<std::vector<Vec3>>& loops) const;

  /// Lambert's formula (geometry/form_factor.h) over the instantiated loops: the exact form factor from
  /// x to the visible part of the light. O(structure size).
  double formFactor(const Vec3& x, const Vec3& n) const;
  /// Area of the instantiated visible region (scene units²).
  double visibleArea(const Vec3& x, const Vec3& n) const;

  const VisibleSource& structure() const { return m_structure; }
  bool empty() const { return m_loops.empty(); }
  /// False when a label of the structure names no feature of the scene (the oracle could not name a
  /// vertex of the visible region: `T(-1)`); nothing is compiled then, and the caller must ask the oracle
  bool valid() const { return m_valid; }

 private:
  /// A line feature as a plane whose cut with the light's plane is the line, at the query point x.
  struct LinePlane {
    enum class Kind : uint8_t { kThroughX, kTangent, kFixed } kind = Kind::kThroughX;
    Vec3 a, b;     ///< kThroughX: the plane through x, a, b
    Vec3 n;        ///< kFixed: normal, offset
    double d = 0;
  };
  struct Instruction {
    enum class Kind : uint8_t { kPoint, kProject, kSourceEdgeLine, kTwoPlanes } kind = Kind::kPoint;
    Vec3 p;                ///< kPoint: the point; kProject: the occluder vertex
    Vec3 si, sj;           ///< kSourceEdgeLine: the source edge
    LinePlane first, second;
  };
  LinePlane linePlane(const Scene& scene, const Feature& f, const std::optional<BackprojectionReceiver>& receiver) const;
  static LinePlane receiverPlane(const BackprojectionReceiver& receiver);
  Vec3 evaluate(const Instruction& ins, const Vec3& x, const Vec3& n) const;

  VisibleSource m_structure;
  Vec3 m_lightNormal;
  double m_lightOffset = 0;
  std::vector<std::vector<Instruction>> m_loops;
  bool m_valid = true;
};

}  // namespace penumbra
