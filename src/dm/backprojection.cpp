#include "dm/backprojection.h"

#include <cmath>
#include <tuple>

#include "geometry/form_factor.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"

namespace penumbra {

namespace {

using FType = Feature::Type;
using Kind = VertexLabel::Kind;

/// The end points of a feature's edge (source edge / occluder edge).
std::pair<Vec3, Vec3> edgeOf(const Scene& scene, const Feature& f) {
  const auto& v = scene.polygons[f.polygon].vertices;
  return {v[f.index], v[(f.index + 1) % v.size()]};
}

}  // namespace

Backprojection::LinePlane Backprojection::receiverPlane(const BackprojectionReceiver& receiver) {
  LinePlane lp;
  lp.kind = LinePlane::Kind::kFixed;
  lp.n = receiver.normal;
  lp.d = receiver.offset;
  return lp;
}

Backprojection::LinePlane Backprojection::linePlane(const Scene& scene, const Feature& f,
                                                   const std::optional<BackprojectionReceiver>& receiver) const {
  LinePlane lp;
  switch (f.type) {
    case FType::kSourceEdge:
    case FType::kOccluderEdge: {
      auto [a, b] = edgeOf(scene, f);
      // An edge in the receiver's plane: the plane through x and it is the tangent plane (see the header)
      if (receiver && std::fabs(dot(receiver->normal, a) - receiver->offset) <= receiver->tolerance &&
          std::fabs(dot(receiver->normal, b) - receiver->offset) <= receiver->tolerance) {
        lp = receiverPlane(*receiver);
        break;
      }
      lp.kind = LinePlane::Kind::kThroughX;
      lp.a = a;
      lp.b = b;
      break;
    }
    case FType::kHorizon:
      // The horizon of every point of a receiver is the receiver's plane, as in the oracle
      // (ExactVisibility's tangent anchor) and the mesh's S'; x's tangent plane without a receiver
      if (receiver) lp = receiverPlane(*receiver);
      else lp.kind = LinePlane::Kind::kTangent;
      break;
    case FType::kOccluderTrace: {
      const Polygon& P = scene.polygons[f.polygon];
      lp.kind = LinePlane::Kind::kFixed;
      lp.n = P.normal;
      lp.d = dot(P.normal, P.vertices[0]);
      break;
    }
    default:
      break;
  }
  return lp;
}

Backprojection::Backprojection(const Scene& scene, int light, const VisibleSource& structure,
                               const std::optional<BackprojectionReceiver>& receiver)
    : m_structure(structure) {
  // Every feature must name a polygon of the scene, and a vertex or edge of it where it names one
  const auto known = [&](const Feature& f) {
    if (f.type == FType::kHorizon) return true;
    if (f.polygon < 0 || f.polygon >= static_cast<int>(scene.polygons.size())) return false;
    if (f.type == FType::kOccluderTrace) return true;
    return f.index >= 0 && f.index < static_cast<int>(scene.polygons[f.polygon].vertices.size());
  };
  for (const VisiblePolygon& poly : structure.polygons) {
    auto check = [&](const VisibleLoop& loop) {
      for (const VertexLabel& label : loop.labels)
        m_valid = m_valid && known(label.a) && (label.kind == Kind::kSourceVertex || label.kind == Kind::kOccluderVertex || known(label.b));
    };
    check(poly.outer);
    for (const VisibleLoop& hole : poly.holes) check(hole);
  }
  if (!m_valid) return;
  const Polygon& L = scene.polygons[light];
  m_lightNormal = L.normal;
  m_lightOffset = dot(L.normal, L.vertices[0]);
  auto compile = [&](const VisibleLoop& loop) {
    std::vector<Instruction> out;
    for (const VertexLabel& label : loop.labels) {
      Instruction ins;
      switch (label.kind) {
        case Kind::kSourceVertex:
          ins.kind = Instruction::Kind::kPoint;
          ins.p = scene.polygons[label.a.polygon].vertices[label.a.index];
          break;
        case Kind::kOccluderVertex:
          ins.kind = Instruction::Kind::kProject;
          ins.p = scene.polygons[label.a.polygon].vertices[label.a.index];
          break;
        default: {
          // Two lines; a source edge with an occluder edge has the closed form of §4.2
          const Feature* se = nullptr;
          const Feature* other = nullptr;
          if (label.a.type == FType::kSourceEdge) se = &label.a, other = &label.b;
          else if (label.b.type == FType::kSourceEdge) se = &label.b, other = &label.a;
          if (se && other->type == FType::kOccluderEdge) {
            ins.kind = Instruction::Kind::kSourceEdgeLine;
            std::tie(ins.si, ins.sj) = edgeOf(scene, *se);
            ins.first = linePlane(scene, *other, receiver);
          } else {
            ins.kind = Instruction::Kind::kTwoPlanes;
            ins.first = linePlane(scene, label.a, receiver);
            ins.second = linePlane(scene, label.b, receiver);
          }
        }
      }
      out.push_back(ins);
    }
    return out;
  };
  for (const VisiblePolygon& poly : structure.polygons) {
    m_loops.push_back(compile(poly.outer));
    for (const VisibleLoop& hole : poly.holes) m_loops.push_back(compile(hole));
  }
}

Vec3 Backprojection::evaluate(const Instruction& ins, const Vec3& x, const Vec3& n) const {
  // Plane of a line feature relative to x: normal m, offset (m·y' = off for y' = y − x)
  auto plane = [&](const LinePlane& lp, Vec3& m) -> double {
    switch (lp.kind) {
      case LinePlane::Kind::kThroughX: m = cross(lp.a - x, lp.b - x); return 0;
      case LinePlane::Kind::kTangent: m = n; return 0;
      case LinePlane::Kind::kFixed: m = lp.n; return lp.d - dot(lp.n, x);
    }
    return 0;
  };
  const double ds = m_lightOffset - dot(m_lightNormal, x);
  switch (ins.kind) {
    case Instruction::Kind::kPoint:
      return ins.p;
    case Instruction::Kind::kProject: {
      const Vec3 w = ins.p - x;
      return x + w * (ds / dot(m_lightNormal, w));
    }
    case Instruction::Kind::kSourceEdgeLine: {
      Vec3 m;
      const double off = plane(ins.first, m);
      const Vec3 d = ins.sj - ins.si;
      const double lambda = (off - dot(m, ins.si - x)) / dot(m, d);
      return ins.si + d * lambda;
    }
    case Instruction::Kind::kTwoPlanes: {
      Vec3 m1, m2;
      const double o1 = plane(ins.first, m1), o2 = plane(ins.second, m2);
      const Vec3& m3 = m_lightNormal;
      // Cramer: y' = (o1 (m2×m3) + o2 (m3×m1) + ds (m1×m2)) / (m1·(m2×m3))
      const Vec3 c12 = cross(m1, m2);
      const double det = dot(c12, m3);
      // Two names of one line (an occluder edge lying in the tangent plane and the horizon): a vertex
      // on that line between its neighbours, which Lambert's formula does not need
      if (!(std::fabs(det) > tol::kParallelSine * length(m1) * length(m2) * length(m3))) return {NAN, NAN, NAN};
      Vec3 y = c12 * ds;
      if (o1 != 0) y += cross(m2, m3) * o1;
      if (o2 != 0) y += cross(m3, m1) * o2;
      return x + y / det;
    }
  }
  return x;
}

void Backprojection::instantiate(const Vec3& x, const Vec3& n, std::vector<std::vector<Vec3>>& loops) const {
  loops.resize(m_loops.size());
  for (size_t i = 0; i < m_loops.size(); ++i) {
    loops[i].clear();
    for (const Instruction& ins : m_loops[i]) {
      const Vec3 v = evaluate(ins, x, n);
      if (isFinite(v)) loops[i].push_back(v);
    }
  }
}

double Backprojection::formFactor(const Vec3& x, const Vec3& n) const {
  if (m_loops.empty()) return 0;
  thread_local std::vector<std::vector<Vec3>> loops;
  instantiate(x, n, loops);
  return pointRegionFormFactor(x, n, loops);
}

double Backprojection::visibleArea(const Vec3& x, const Vec3& n) const {
  if (m_loops.empty()) return 0;
  thread_local std::vector<std::vector<Vec3>> loops;
  instantiate(x, n, loops);
  double area = 0;
  for (const auto& loop : loops) area += 0.5 * dot(newellNormal(loop), m_lightNormal);
  return area;
}

}  // namespace penumbra
