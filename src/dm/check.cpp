#include "dm/check.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>

#include "core/rng.h"
#include "core/timer.h"
#include "geometry/tolerances.h"

namespace penumbra {

std::string structureString(const VisibleSource& s) {
  std::string out;
  for (const VisiblePolygon& p : s.polygons) {
    out += "[";
    for (size_t i = 0; i < p.outer.labels.size(); ++i) {
      if (i) out += ' ';
      out += toString(p.outer.labels[i]);
    }
    for (const VisibleLoop& h : p.holes) {
      out += " | hole:";
      for (const VertexLabel& l : h.labels) {
        out += ' ';
        out += toString(l);
      }
    }
    out += "]";
  }
  return out.empty() ? "(empty)" : out;
}

namespace {

double segmentDistance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(a[0] + t * dx - q[0], a[1] + t * dy - q[1]);
}

/// The end points of edge feature f (a light or occluder edge).
std::array<Vec3, 2> endPoints(const Scene& scene, const Feature& f) {
  const auto& v = scene.polygons[f.polygon].vertices;
  return {v[f.index], v[(f.index + 1) % v.size()]};
}

/// The structure up to the naming of the horizon line (receivers whose plane cuts the light). From a
/// point of the receiver's plane, an occluder edge lying in that plane projects onto the horizon line,
/// and so does every occluder vertex in the plane: the oracle names a vertex on that line by any of
/// them, by rounding (the query point is a hair off the plane). Normalised form of a loop: each vertex on
/// the horizon line gets a name independent of that choice (the light edge it is on, the in-plane
/// occluder vertex it is, which is also where an occluder edge ending in the plane crosses the horizon,
/// or the occluder edge crossing the horizon there); each maximal run of consecutive vertices on the
/// horizon line is one straight piece of boundary along it, so only its first and last vertices are
/// kept (the others are collinear, or the tips of zero-width spikes along the line: slivers of width
/// ~1e-16 that the rounded point sees); a loop with every vertex on the horizon line has zero area for
/// a point in the plane and is dropped. Loops are rotated to start at their smallest name, holes and
/// polygons sorted.
using LabelLoops = std::vector<std::vector<std::vector<std::string>>>;
LabelLoops horizonNormalised(const VisibleSource& vs, const Scene& scene, const DmReceiver& r, double touch) {
  auto onPlane = [&](const Vec3& p) { return std::fabs(dot(r.normal, p) - r.offset) <= touch; };
  auto edgeEnds = [&](const Feature& f) { return endPoints(scene, f); };
  // A line on the horizon: the horizon itself, and edges lying in the receiver's plane (an occluder
  // edge, or a light edge: a box side aligned with the light's edge, whose ends are 0 and 5e-20 off
  // the plane, stress seed 72, where the oracle names the corner by either line)
  auto inPlane = [&](const Feature& f) {
    if (f.type == Feature::Type::kHorizon) return true;
    if (f.type != Feature::Type::kOccluderEdge && f.type != Feature::Type::kSourceEdge) return false;
    const auto e = edgeEnds(f);
    return onPlane(e[0]) && onPlane(e[1]);
  };
  auto point = [](const Vec3& p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "H@(%.17g %.17g %.17g)", p.x, p.y, p.z);
    return std::string(buf);
  };
  // The name of a vertex on the horizon line ("" for a vertex off it, "*" for one between two lines of
  // the horizon: a collinear vertex of no position)
  auto horizonName = [&](const VertexLabel& lb) -> std::string {
    // A light vertex on the receiver's plane is on the horizon line: the oracle's rounded query point
    // sees it either as itself or clipped into the two crossings of its edges with the horizon
    if (lb.kind == VertexLabel::Kind::kSourceVertex) {
      const Vec3 v = scene.polygons[lb.a.polygon].vertices[lb.a.index];
      return onPlane(v) ? toString(lb) : "";
    }
    if (lb.kind == VertexLabel::Kind::kOccluderVertex) {
      const Vec3 v = scene.polygons[lb.a.polygon].vertices[lb.a.index];
      return onPlane(v) ? point(v) : "";
    }
    const bool ia = inPlane(lb.a), ib = inPlane(lb.b);
    if (ia && ib) return "*";
    if (!ia && !ib) return "";
    const Feature& other = ia ? lb.b : lb.a;
    if (other.type == Feature::Type::kOccluderEdge) {
      const auto e = edgeEnds(other);
      if (onPlane(e[0])) return point(e[0]);
      if (onPlane(e[1])) return point(e[1]);
      auto key = [](const Vec3& p) { return std::array<double, 3>{p.x, p.y, p.z}; };
      const Vec3 a = key(e[0]) < key(e[1]) ? e[0] : e[1], b = key(e[0]) < key(e[1]) ? e[1] : e[0];
      return "Hx" + point(a) + point(b);
    }
    // A light edge crossing the horizon at its end point on the receiver's plane crosses it at that vertex
    if (other.type == Feature::Type::kSourceEdge) {
      const auto e = edgeEnds(other);
      const size_t n = scene.polygons[other.polygon].vertices.size();
      if (onPlane(e[0]) != onPlane(e[1]))
        return toString(Feature{Feature::Type::kSourceVertex, other.polygon, onPlane(e[0]) ? other.index : static_cast<int>((other.index + 1) % n)});
    }
    return "Hx" + toString(other);
  };
  auto loop = [&](const VisibleLoop& l) {
    const size_t n = l.labels.size();
    std::vector<std::string> name(n);
    bool offHorizon = false;
    for (size_t i = 0; i < n; ++i) {
      name[i] = horizonName(l.labels[i]);
      offHorizon = offHorizon || name[i].empty();
    }
    std::vector<std::string> out;
    if (!offHorizon) return out;  // zero area
    // Start after an off-horizon vertex so that no run wraps around
    size_t start = 0;
    while (!name[start].empty()) ++start;
    for (size_t k = 1; k <= n; ++k) {
      const size_t i = (start + k) % n;
      if (name[i].empty()) {
        out.push_back(toString(l.labels[i]));
        continue;
      }
      // A run of vertices on the horizon line: its first and last named vertices
      std::vector<std::string> run;
      while (k <= n && !name[(start + k) % n].empty()) {
        if (name[(start + k) % n] != "*") run.push_back(name[(start + k) % n]);
        ++k;
      }
      --k;
      if (!run.empty()) out.push_back(run.front());
      if (run.size() > 1 && run.back() != run.front()) out.push_back(run.back());
    }
    std::rotate(out.begin(), std::min_element(out.begin(), out.end()), out.end());
    return out;
  };
  LabelLoops polys;
  for (const VisiblePolygon& p : vs.polygons) {
    std::vector<std::vector<std::string>> loops{loop(p.outer)};
    if (loops[0].empty()) continue;  // zero area
    std::vector<std::vector<std::string>> holes;
    for (const VisibleLoop& h : p.holes)
      if (auto hl = loop(h); !hl.empty()) holes.push_back(std::move(hl));
    std::sort(holes.begin(), holes.end());
    loops.insert(loops.end(), holes.begin(), holes.end());
    polys.push_back(std::move(loops));
  }
  std::sort(polys.begin(), polys.end());
  return polys;
}

/// Whether a structure has a vertex on the horizon line.
bool hasHorizon(const VisibleSource& vs) {
  auto loop = [](const VisibleLoop& l) {
    for (const VertexLabel& lb : l.labels)
      if (lb.kind == VertexLabel::Kind::kHorizon) return true;
    return false;
  };
  for (const VisiblePolygon& p : vs.polygons) {
    if (loop(p.outer)) return true;
    for (const VisibleLoop& h : p.holes)
      if (loop(h)) return true;
  }
  return false;
}

/// The structures of two points renamed so that collinear features have one name (stress seeds 35, 54, 69,
/// 166 and 184 with their receivers split along contact footprints). Two edges (light or occluder) on one
/// 3D line (each end of each within `touch` of the other's line: the pieces of a receiver or of a light
/// split by `--contact-split` keep the input polygon's edges, cut at points computed in doubles, and a box
/// top split off a light shares its cut edge with the light piece) project onto one line from every point,
/// so a boundary running along that line is one straight piece whichever segment names it, and where it
/// passes from one segment to the next the "crossing" of the two is no vertex of the region. Both
/// structures are rewritten: every edge they mention named by the smallest edge (Feature order: light
/// edges first) on its line; a crossing of two edges of one line dropped; a crossing of two lines where
/// an end of a segment of one lies on the other named by that end (the smallest such vertex: the same point,
/// e.g. a light piece's corner on a box top's edge, or an occluder vertex on a light edge); equal
/// neighbours merged; a vertex on a line that both its neighbours are on dropped (a straight vertex);
/// loops left with fewer than three vertices dropped (zero area); loops, holes and
/// polygons in canonical order again (VisibleSource). Labels only, no points. `atEnds` false: crossings
/// at an end are kept as crossings (the form the horizon normalisation names).
std::pair<VisibleSource, VisibleSource> collinearRenamed(const VisibleSource& a, const VisibleSource& b, const Scene& scene,
                                                         double touch, bool atEnds) {
  auto isEdge = [](const Feature& f) {
    return f.type == Feature::Type::kOccluderEdge || f.type == Feature::Type::kSourceEdge;
  };
  std::vector<Feature> edges;
  auto collect = [&](const VisibleSource& vs) {
    for (const VisiblePolygon& p : vs.polygons) {
      auto loop = [&](const VisibleLoop& l) {
        for (const VertexLabel& lb : l.labels)
          for (const Feature& f : {lb.a, lb.b})
            if (isEdge(f)) edges.push_back(f);
      };
      loop(p.outer);
      for (const VisibleLoop& h : p.holes) loop(h);
    }
  };
  collect(a);
  collect(b);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  auto ends = [&](const Feature& f) { return endPoints(scene, f); };
  auto endFeatures = [&](const Feature& f) {
    const int m = static_cast<int>(scene.polygons[f.polygon].vertices.size());
    const Feature::Type t = f.type == Feature::Type::kSourceEdge ? Feature::Type::kSourceVertex : Feature::Type::kOccluderVertex;
    return std::array<Feature, 2>{Feature{t, f.polygon, f.index}, Feature{t, f.polygon, (f.index + 1) % m}};
  };
  auto onLine = [&](const Vec3& p, const std::array<Vec3, 2>& e) {
    const Vec3 d = e[1] - e[0];
    const double l = length(d);
    return l > 0 && length(cross(p - e[0], d)) <= touch * l;
  };
  // Each edge named by the smallest edge (in Feature order) on its line
  std::map<Feature, Feature> canon;
  for (size_t i = 0; i < edges.size(); ++i) {
    canon[edges[i]] = edges[i];
    const auto ei = ends(edges[i]);
    for (size_t j = 0; j < i; ++j) {
      const auto ej = ends(edges[j]);
      if (onLine(ei[0], ej) && onLine(ei[1], ej) && onLine(ej[0], ei) && onLine(ej[1], ei)) {
        canon[edges[i]] = canon[edges[j]];
        break;
      }
    }
  }
  auto name = [&](const Feature& f) { return isEdge(f) ? canon.at(f) : f; };
  std::map<Feature, std::vector<Feature>> members;  // the edges of each line, by its name
  for (const Feature& e : edges) members[canon.at(e)].push_back(e);
  auto loop = [&](const VisibleLoop& l) {
    std::vector<VertexLabel> out;
    auto push = [&](const VertexLabel& lb) {
      if (out.empty() || out.back() != lb) out.push_back(lb);
    };
    for (const VertexLabel& lb : l.labels) {
      if (!lb.a.isLine() || !lb.b.isLine()) {  // a vertex
        push(lb);
        continue;
      }
      const Feature fa = name(lb.a), fb = name(lb.b);
      if (isEdge(lb.a) && isEdge(lb.b)) {
        if (fa == fb) continue;  // two segments of one line: no vertex of the region
        // The crossing at an end of an edge of one of the two lines is that end (the same point whichever
        // segment of the line the label names: the candidates are every segment's ends)
        std::optional<Feature> at;
        for (const auto& [line, other] : {std::pair{fa, fb}, std::pair{fb, fa}})
          if (atEnds)
          for (const Feature& e : members.at(line)) {
            const auto pe = ends(e);
            const auto fe = endFeatures(e);
            for (int k = 0; k < 2; ++k)
              if (onLine(pe[k], ends(other)) && (!at || fe[k] < *at)) at = fe[k];
          }
        if (at) {
          push(VertexLabel::point(*at));
          continue;
        }
      }
      if (fa.type == Feature::Type::kSourceEdge && fb.type == Feature::Type::kSourceEdge) {
        VertexLabel r = lb;  // two light edges meeting nowhere near an end: kept as they are, renamed
        r.a = std::min(fa, fb);
        r.b = std::max(fa, fb);
        push(r);
        continue;
      }
      push(VertexLabel::lines(fa, fb));
    }
    while (out.size() > 1 && out.front() == out.back()) out.pop_back();
    // A vertex on a line along which the boundary runs on both sides of it (its two neighbours are on
    // that line) is a straight vertex of no position: the end of one segment of the line where the next
    // begins (stress seed 694: a split piece's corner between two collinear boundary pieces)
    auto onLabelLine = [&](const VertexLabel& lb, const Feature& line) { return lb.a == line || lb.b == line; };
    for (bool dropped = true; dropped && out.size() > 3;) {
      dropped = false;
      for (size_t i = 0; i < out.size() && out.size() > 3; ++i) {
        const VertexLabel& v = out[i];
        if (v.kind != VertexLabel::Kind::kSourceVertex && v.kind != VertexLabel::Kind::kOccluderVertex) continue;
        const VertexLabel& prev = out[(i + out.size() - 1) % out.size()];
        const VertexLabel& next = out[(i + 1) % out.size()];
        for (const Feature& line : {prev.a, prev.b}) {
          if (!isEdge(line) || !onLabelLine(next, line) || !onLine(scene.polygons[v.a.polygon].vertices[v.a.index], ends(line)))
            continue;
          out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
          dropped = true;
          break;
        }
      }
    }
    if (out.size() < 3) out.clear();  // zero area
    if (!out.empty()) std::rotate(out.begin(), std::min_element(out.begin(), out.end()), out.end());
    VisibleLoop r;
    r.labels = std::move(out);
    return r;
  };
  auto renamed = [&](const VisibleSource& vs) {
    VisibleSource r;
    r.formFactor = vs.formFactor;
    r.unoccludedFormFactor = vs.unoccludedFormFactor;
    for (const VisiblePolygon& p : vs.polygons) {
      VisiblePolygon q{loop(p.outer), {}};
      if (q.outer.labels.empty()) continue;  // zero area
      for (const VisibleLoop& h : p.holes)
        if (VisibleLoop hl = loop(h); !hl.labels.empty()) q.holes.push_back(std::move(hl));
      std::sort(q.holes.begin(), q.holes.end(), [](const VisibleLoop& x, const VisibleLoop& y) { return x.labels < y.labels; });
      r.polygons.push_back(std::move(q));
    }
    std::sort(r.polygons.begin(), r.polygons.end(),
              [](const VisiblePolygon& x, const VisiblePolygon& y) { return x.outer.labels < y.outer.labels; });
    return r;
  };
  return {renamed(a), renamed(b)};
}

}  // namespace

/// Connected unions of faces of equal structure on one receiver (DmCheckResult::structuralRegions):
/// faces are adjacent when they share a triangle edge (the triangulations of two faces meet along their
/// common arrangement edges, with the same double end points).
static uint64_t structuralRegions(const DmReceiver& r, const EventSet& events,
                                  std::array<uint64_t, kDmEventTypes>& superfluous) {
  const size_t n = r.faces.size();
  std::vector<size_t> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const std::map<DmTriangleEdge, std::vector<int>> sides = facesAlongTriangleEdges(r.faces);
  // Faces the oracle could not label (no backprojection) have no known structure: never merged, as in
  // the mesh's own merge (DmOptions::mergeEqualStructures)
  auto same = [&](size_t f, size_t g) { return sameLabelledStructure(r.faces[f], r.faces[g]); };
  for (const auto& [edge, faces] : sides)  // every pair: a tiny edge may be shared by more than two faces
    for (size_t i = 0; i < faces.size(); ++i)
      for (size_t j = i + 1; j < faces.size(); ++j)
        if (faces[i] != faces[j] && same(faces[i], faces[j])) parent[find(faces[j])] = find(faces[i]);
  for (const DmEdge2& e : r.edges) {
    auto it = sides.find(dmTriangleEdge(e.a, e.b));
    if (it == sides.end() || it->second.size() != 2) continue;
    const size_t f = it->second[0], g = it->second[1];
    if (f == g || !same(f, g)) continue;
    int type = kDmEventTypes;
    for (int gen : e.generators)
      type = std::min(type, gen < 0 ? 0 : static_cast<int>(events.generators[gen].type));
    if (type < kDmEventTypes) ++superfluous[type];
  }
  uint64_t regions = 0;
  for (size_t i = 0; i < n; ++i) regions += find(i) == i;
  return regions;
}

DmCheckResult checkDiscontinuityMesh(const DiscontinuityMesh& dm, const DmCheckOptions& options) {
  Timer timer;
  DmCheckResult result;
  std::mutex mutex;
  const Scene& scene = dm.scene();
  const double diagonal = length(scene.bounds().diagonal());
  const double sliverWidth = tol::kWeld * diagonal;
  const double touch = tol::kTouch * length(scene.bounds().diagonal());
  for (const DmLight& l : dm.lights()) {
    for (const DmReceiver& r : l.receivers) {
      result.structuralRegions += structuralRegions(r, l.events, result.superfluousEdges);
      // EEE polylines on this receiver: the only places where a mismatch may be excused. They are the
      // traces as computed, not the arrangement's EEE edges: the merge of equal-structure faces drops a
      // chord where the faces on both sides got one structure, which happens where the conic crosses
      // from one side of its chord to the other (stress seed 205: a 5-unit chord, 2.5e-5 from the conic)
      std::vector<std::array<Vec2, 2>> eee;
      for (const DmTrace& t : l.events.traces[l.receiverOf[r.polygon]])
        if (l.events.generators[t.generator].type == DmEventType::kEEE) eee.push_back({r.to2D(t.a), r.to2D(t.b)});
      // A receiver whose plane passes through a light vertex (within kTouch) sees the light clipped by a
      // sliver or not, by the rounding of the query point: the horizon equivalence applies as for
      // receivers whose plane cuts the light
      bool touchesLight = false;
      for (const Vec3& v : scene.polygons[l.light].vertices)
        touchesLight = touchesLight || std::fabs(dot(r.normal, v) - r.offset) <= touch;
      tbb::parallel_for(size_t(0), r.faces.size(), [&](size_t fi) {
        const DmFace& face = r.faces[fi];
        auto twiceArea = [](const auto& t) {
          return std::fabs((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]));
        };
        double face2D = 0;
        for (const auto& t : face.triangles) face2D += twiceArea(t);
        // A face merged from arrangement faces of equal structure (DmFace::parts) is checked part by part,
        // each as the face it was: the same points per part, and slivers told apart as before
        std::vector<size_t> ends(face.parts.begin(), face.parts.end());
        if (ends.empty()) ends.push_back(face.triangles.size());
        uint64_t points = 0, bad = 0, excused = 0, horizon = 0, collinearCount = 0, edgeOn = 0, ffWrong = 0, labelOnly = 0, withinResolution = 0;
        uint64_t sliverParts = 0;
        double sliverArea = 0, checkedArea = 0, badArea = 0;
        double maxMismatchDiff = 0;
        double maxDiff = 0, maxDiffUnoccluded = 0;
        Vec3 maxAt;
        DmCheckMismatch first;
        for (size_t pi = 0, begin = 0; pi < ends.size(); begin = ends[pi++]) {
          const size_t end = ends[pi];
          Rng rng(pi == 0 ? mixSeed(options.seed, static_cast<uint64_t>(l.light), static_cast<uint64_t>(r.polygon) * 1000003u + fi)
                          : mixSeed(options.seed, static_cast<uint64_t>(l.light), mixSeed(static_cast<uint64_t>(r.polygon) * 1000003u + fi, pi, 0x5ca1ab1e)));
          double total = 0;
          std::vector<double> cum;
          for (size_t ti = begin; ti < end; ++ti) {
            total += twiceArea(face.triangles[ti]);
            cum.push_back(total);
          }
          const double partArea = face2D > 0 ? face.area * (total / face2D) : face.area;
          double width = 0;
          for (size_t ti = begin; ti < end; ++ti) {
            const auto& t = face.triangles[ti];
            double longest = 0;
            for (int k = 0; k < 3; ++k)
              longest = std::max(longest, std::hypot(t[(k + 1) % 3][0] - t[k][0], t[(k + 1) % 3][1] - t[k][1]));
            if (longest > 0) width = std::max(width, twiceArea(t) / longest);
          }
          if (width < sliverWidth) {
            ++sliverParts;
            sliverArea += partArea;
            continue;
          }
          checkedArea += partArea;
          const uint64_t badBefore = bad;
          for (int k = 0; k < options.samplesPerFace && total > 0; ++k) {
            const double pick = rng.uniform() * total;
            const size_t ti = begin + std::min<size_t>(std::lower_bound(cum.begin(), cum.end(), pick) - cum.begin(), cum.size() - 1);
            const auto& t = face.triangles[ti];
            double u = rng.uniform(), v = rng.uniform();
            if (u + v > 1) u = 1 - u, v = 1 - v;
            const Vec2 q{t[0][0] + u * (t[1][0] - t[0][0]) + v * (t[2][0] - t[0][0]),
                                          t[0][1] + u * (t[1][1] - t[0][1]) + v * (t[2][1] - t[0][1])};
            const Vec3 x = r.to3D(q);
            ++points;
            const VisibleSource vs = dm.oracle().visibleSource(x, r.normal, r.polygon, l.light, VisibleSourceDetail::kLabels);
            const bool same = sameStructure(vs, face.backprojection.structure());
            // Horizon-equivalent: the same region up to measure zero, and never a different form factor.
            // Where the receiver's plane cuts the light, or either structure has a vertex on the horizon
            // (a receiver the DM does not count as straddling whose plane still clips the light at x, by a
            // sliver of rounding or more: stress seed 252 with --contact-split, a split piece's own edge
            // named by the oracle where the face says horizon)
            const bool horizonApplies = r.straddles || touchesLight || hasHorizon(vs) || hasHorizon(face.backprojection.structure());
            const bool equivalent =
                !same && horizonApplies &&
                horizonNormalised(vs, scene, r, touch) == horizonNormalised(face.backprojection.structure(), scene, r, touch) &&
                std::fabs(face.backprojection.formFactor(x, r.normal) - vs.formFactor) <=
                    tol::kLabelOnlyTolerance * vs.unoccludedFormFactor;
            // Collinear-equivalent: the same region, its straight boundary pieces named by other segments
            // of one line (collinearEquivalent); never a different form factor
            // (and, where the horizon equivalence applies, the two so renamed horizon-equivalent)
            bool collinear = false;
            if (!same && !equivalent &&
                std::fabs(face.backprojection.formFactor(x, r.normal) - vs.formFactor) <=
                    tol::kLabelOnlyTolerance * vs.unoccludedFormFactor) {
              // With crossings at a segment's end named by that end, and without (the horizon normalisation
              // names a point of the horizon by the edge crossing it, not by a vertex that lies there:
              // stress seed 252 with --contact-split)
              for (const bool atEnds : {true, false}) {
                const auto [ra, rb] = collinearRenamed(vs, face.backprojection.structure(), scene, touch, atEnds);
                collinear = collinear || sameStructure(ra, rb) ||
                            (horizonApplies && horizonNormalised(ra, scene, r, touch) == horizonNormalised(rb, scene, r, touch));
              }
            }
            if (equivalent) {
              ++horizon;
            } else if (collinear) {
              ++collinearCount;
            } else if (!same && std::fabs(vs.unoccludedFormFactor) <= tol::kEdgeOnFormFactor &&
                       std::fabs(vs.formFactor) <= tol::kEdgeOnFormFactor &&
                       std::fabs(face.backprojection.formFactor(x, r.normal)) <= tol::kEdgeOnFormFactor) {
              ++edgeOn;
            } else if (!same) {
              bool nearEee = false;
              for (const auto& e : eee) nearEee = nearEee || segmentDistance(q, e[0], e[1]) <= l.events.eeeChord;
              if (nearEee) {
                ++excused;
                continue;
              }
              // Is it only the labels, or the form factor too?
              const double fFace = face.backprojection.formFactor(x, r.normal);
              const double diff = std::fabs(fFace - vs.formFactor) / std::max(vs.unoccludedFormFactor, tol::kDivisionFloor);
              const bool wrong = !(diff <= tol::kLabelOnlyTolerance);
              (wrong ? ffWrong : labelOnly)++;
              double edgeDistance = INFINITY;
              for (const DmEdge2& e : r.edges) edgeDistance = std::min(edgeDistance, segmentDistance(q, e.a, e.b));
              if (edgeDistance <= sliverWidth) ++withinResolution;
              maxMismatchDiff = std::max(maxMismatchDiff, std::isfinite(diff) ? diff : 1 / tol::kDivisionFloor);
              if (bad++ == 0 || (wrong && !first.formFactorWrong)) {
                first = {l.light, r.polygon, static_cast<int>(fi), partArea, x,
                         structureString(face.backprojection.structure()), structureString(vs),
                         fFace, vs.formFactor, vs.unoccludedFormFactor, wrong, edgeDistance / diagonal};
              }
              continue;
            }
            const double f = face.backprojection.formFactor(x, r.normal);
            const double diff = std::fabs(f - vs.formFactor);
            if (vs.unoccludedFormFactor > 0) maxDiffUnoccluded = std::max(maxDiffUnoccluded, diff / vs.unoccludedFormFactor);
            if (std::fabs(vs.formFactor) >= tol::kRelativeFormFactorFloor * vs.unoccludedFormFactor && vs.formFactor != 0 &&
                diff / std::fabs(vs.formFactor) > maxDiff)
              maxDiff = diff / std::fabs(vs.formFactor), maxAt = x;
          }
          if (bad > badBefore) badArea += partArea;
        }
        std::lock_guard lock(mutex);
        result.sliverFaces += sliverParts;
        result.sliverArea += sliverArea;
        result.totalArea += sliverArea;
        if (sliverParts == ends.size()) return;
        result.points += points;
        result.excusedPoints += excused;
        result.horizonEquivalentPoints += horizon;
        result.collinearEquivalentPoints += collinearCount;
        result.edgeOnPoints += edgeOn;
        result.maxFormFactorDiffOfUnoccluded = std::max(result.maxFormFactorDiffOfUnoccluded, maxDiffUnoccluded);
        if (maxDiff > result.maxRelativeFormFactorDiff) {
          result.maxRelativeFormFactorDiff = maxDiff;
          result.maxDiffPoint = maxAt;
          result.maxDiffReceiver = r.polygon;
          result.maxDiffFace = static_cast<int>(fi);
        }
        result.totalArea += checkedArea;
        if (bad > 0) {
          result.mismatchedPoints += bad;
          result.formFactorWrongPoints += ffWrong;
          result.labelOnlyPoints += labelOnly;
          result.withinResolutionPoints += withinResolution;
          result.maxMismatchFormFactorDiff = std::max(result.maxMismatchFormFactorDiff, maxMismatchDiff);
          result.mismatchedFaces++;
          result.mismatchedArea += badArea;
          if (static_cast<int>(result.mismatches.size()) < options.maxReported) result.mismatches.push_back(first);
        }
      });
      result.faces += r.faces.size();
    }
  }
  (void)scene;
  std::sort(result.mismatches.begin(), result.mismatches.end(),
            [](const DmCheckMismatch& a, const DmCheckMismatch& b) { return a.area > b.area; });
  result.seconds = timer.seconds();
  return result;
}

}  // namespace penumbra
