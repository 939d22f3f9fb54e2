#include "visibility/visible_source.h"

#include <algorithm>
#include <utility>

#include "core/error.h"

namespace penumbra {

VertexLabel VertexLabel::point(const Feature& f) {
  PENUMBRA_DCHECK(!f.isLine(), "point label from a line feature");
  VertexLabel l;
  l.kind = f.type == Feature::Type::kSourceVertex ? Kind::kSourceVertex : Kind::kOccluderVertex;
  l.a = f;
  return l;
}

VertexLabel VertexLabel::lines(const Feature& f, const Feature& g) {
  PENUMBRA_DCHECK(f.isLine() && g.isLine() && f != g, "line label from non-line or equal features");
  VertexLabel l;
  l.a = std::min(f, g);
  l.b = std::max(f, g);
  using T = Feature::Type;
  // Types are ordered source edge < occluder edge < horizon < trace, so b carries the rarer one
  if (l.b.type == T::kOccluderTrace) {
    l.kind = Kind::kTrace;
  } else if (l.b.type == T::kHorizon) {
    l.kind = Kind::kHorizon;
  } else if (l.a.type == T::kSourceEdge && l.b.type == T::kOccluderEdge) {
    l.kind = Kind::kSourceEdgeOccluderEdge;
  } else if (l.a.type == T::kOccluderEdge) {
    l.kind = Kind::kOccluderEdgeOccluderEdge;
  } else {
    // Two source edges meet only at a source vertex, which is labelled as a point
    PENUMBRA_DCHECK(false, "two source edges as a crossing");
    l.kind = Kind::kSourceEdgeOccluderEdge;
  }
  return l;
}

std::string toString(const Feature& f) {
  switch (f.type) {
    case Feature::Type::kSourceVertex: return "SV(" + std::to_string(f.index) + ")";
    case Feature::Type::kSourceEdge: return "SE(" + std::to_string(f.index) + ")";
    case Feature::Type::kOccluderVertex:
      return "OV(" + std::to_string(f.polygon) + ":" + std::to_string(f.index) + ")";
    case Feature::Type::kOccluderEdge:
      return "OE(" + std::to_string(f.polygon) + ":" + std::to_string(f.index) + ")";
    case Feature::Type::kHorizon: return "H";
    case Feature::Type::kOccluderTrace: return "T(" + std::to_string(f.polygon) + ")";
  }
  return "?";
}

std::string toString(const VertexLabel& label) {
  if (label.kind == VertexLabel::Kind::kSourceVertex || label.kind == VertexLabel::Kind::kOccluderVertex)
    return toString(label.a);
  return toString(label.a) + "x" + toString(label.b);
}

namespace {

bool sameLoop(const VisibleLoop& a, const VisibleLoop& b) { return a.labels == b.labels; }

}  // namespace

bool sameStructure(const VisibleSource& a, const VisibleSource& b) {
  if (a.polygons.size() != b.polygons.size()) return false;
  for (size_t i = 0; i < a.polygons.size(); ++i) {
    const VisiblePolygon& pa = a.polygons[i];
    const VisiblePolygon& pb = b.polygons[i];
    if (!sameLoop(pa.outer, pb.outer) || pa.holes.size() != pb.holes.size()) return false;
    for (size_t h = 0; h < pa.holes.size(); ++h)
      if (!sameLoop(pa.holes[h], pb.holes[h])) return false;
  }
  return true;
}

}  // namespace penumbra
