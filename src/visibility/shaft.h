#pragma once
/// Exact classification of the visibility between a convex receiver element and a convex light source:
/// the shaft (convex hull of the two) is tested against every scene polygon. Double precision with the
/// decisions made conservatively, so that the two definite answers are proofs:
///  - kUnoccluded: no polygon can reach into the shaft (each is strictly beyond a facet plane of the hull);
///  - kOccluded: one convex polygon blocks every segment from a corner of the element to a vertex of the
///    light, hence (the central projections of convex sets being convex) every segment from the element
///    to the light;
///  - kPartial otherwise (which includes "not proven either way").
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/vec3.h"
#include "scene/scene.h"

namespace penumbra {

enum class ShaftClass : uint8_t { kUnoccluded, kPartial, kOccluded };

/// Classifies the visibility between the convex polygon `element` (lying on scene polygon `receiver`) and
/// the light polygon `light`. The receiver and the light are never occluders. O(polygons × hull facets).
ShaftClass classifyShaft(const Scene& scene, std::span<const Vec3> element, int receiver, int light);

}  // namespace penumbra
