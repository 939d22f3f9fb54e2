#pragma once
/// A backprojection (ARCHITECTURE §4.2): the labelled structure of the visible source, constant over a
/// discontinuity-mesh face, compiled so that the visible source and its exact form factor can be
/// instantiated at any point of the face in time proportional to the structure's size.
#include <cstdint>
#include <vector>

#include "geometry/vec3.h"
#include "scene/scene.h"
#include "visibility/visible_source.h"

namespace penumbra {

class Backprojection {
 public:
  Backprojection() = default;
  /// Compiles `structure` (labelled, VisibleSourceDetail::kLabels) for light polygon `light` of `scene`.
  Backprojection(const Scene& scene, int light, const VisibleSource& structure);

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
  LinePlane linePlane(const Scene& scene, const Feature& f) const;
  Vec3 evaluate(const Instruction& ins, const Vec3& x, const Vec3& n) const;

  VisibleSource m_structure;
  Vec3 m_lightNormal;
  double m_lightOffset = 0;
  std::vector<std::vector<Instruction>> m_loops;
};

}  // namespace penumbra
