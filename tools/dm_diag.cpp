// dm_diag: diagnostics of the discontinuity mesh's completeness check on a shipped scene (printed
// figures, no assertions; they were disabled GoogleTest cases in tests/dm until issue 13). Usage: see
// usage() or run without arguments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>

#include "support/built_dm.h"
#include "dm/check.h"
#include "dm/eee.h"
#include "dm/events_internal.h"
#include "geometry/polygon.h"

namespace penumbra {
/// DM_DIAG_NOMERGE: the arrangement's faces as they are (DmOptions::mergeEqualStructures off).
inline DmOptions diagOptions() {
  DmOptions o;
  o.mergeEqualStructures = std::getenv("DM_DIAG_NOMERGE") == nullptr;
  return o;
}

int usage() {
  std::fprintf(stderr,
               "usage: DM_DIAG_SCENE=NAME dm_diag mismatches|areas|coplanar\n"
               "  mismatches  per mismatching face of the completeness check: the labels that differ and the EEE\n"
               "              triples of their features (DM_DIAG_K=16 points per face, DM_DIAG_TRIPLES, DM_DIAG_ONLY=\n"
               "              receiver:face, DM_DIAG_FULL, DM_DIAG_AT=x,z, DM_DIAG_RADIUS, DM_DIAG_SCAN, DM_DIAG_GEN,\n"
               "              DM_DIAG_DESCRIBE=a,b,c)\n"
               "  areas       per receiver (DM_DIAG_RECEIVER), the faces' areas against the receiver's\n"
               "  coplanar    per receiver, the degenerate coplanar trace pieces (DM_DIAG_LIST: every piece)\n"
               "NAME is a shipped scene (scenes/NAME/NAME.json).\n");
  return 2;
}

int mismatches() {
  const char* name = std::getenv("DM_DIAG_SCENE");
  if (!name) return usage();
  const int k = std::getenv("DM_DIAG_K") ? std::atoi(std::getenv("DM_DIAG_K")) : 16;
  Built b;
  b.scene = std::strchr(name, '/') ? loadScene(name) : shippedScene(name);  // a path, or a shipped scene's name
  b.build(diagOptions());
  DmCheckOptions co;
  co.samplesPerFace = k;
  co.maxReported = 100000;
  const DmCheckResult r = checkDiscontinuityMesh(*b.dm, co);
  std::printf("%s: faces %llu mismatched faces %llu points %llu area %.4g%%\n", name, (unsigned long long)r.faces,
              (unsigned long long)r.mismatchedFaces, (unsigned long long)r.mismatchedPoints, 100 * r.mismatchedAreaFraction());
  const int light = b.scene.lights[0];
  dm::LightContext ctx(b.scene, light);
  dm::computeEvents(ctx, {});
  auto canonical = [&](const Feature& f) -> int {
    if (f.type == Feature::Type::kSourceEdge) return -1 - f.index;
    if (f.type != Feature::Type::kOccluderEdge) return 1 << 30;
    // By position: occluders clipped to the light's front have their own edge numbering
    const auto& v = b.scene.polygons[f.polygon].vertices;
    const Vec3 p = v[f.index], q = v[(f.index + 1) % v.size()];
    for (size_t e = 0; e < ctx.edges.size(); ++e) {
      const Vec3 a = ctx.vertices[ctx.edges[e].a], c = ctx.vertices[ctx.edges[e].b];
      if ((a == p && c == q) || (a == q && c == p)) return static_cast<int>(e);
    }
    // A clipped edge: both ends on the segment pq
    auto onSegment = [&](const Vec3& w) {
      const Vec3 d = q - p;
      const double t = dot(w - p, d) / dot(d, d);
      return t >= -1e-12 && t <= 1 + 1e-12 && length(p + d * t - w) <= 1e-12 * length(d);
    };
    for (size_t e = 0; e < ctx.edges.size(); ++e)
      if (onSegment(ctx.vertices[ctx.edges[e].a]) && onSegment(ctx.vertices[ctx.edges[e].b])) return static_cast<int>(e);
    return 1 << 30;
  };
  if (std::getenv("DM_DIAG_SPRIME"))  // each receiver's S' (the light clipped to its front) and its plane values
    for (const dm::Receiver& rc : ctx.receivers) {
      std::printf("receiver %d S':", rc.polygon);
      for (const Vec3& v : rc.sPrime) std::printf(" (%.12g %.12g %.12g | %.3g)", v.x, v.y, v.z, rc.plane.value(v));
      std::printf("\n");
    }
  const bool triples = std::getenv("DM_DIAG_TRIPLES") != nullptr;
  const char* only = std::getenv("DM_DIAG_ONLY");  // "receiver:face"
  for (const DmCheckMismatch& m : r.mismatches) {
    if (only && std::to_string(m.receiver) + ":" + std::to_string(m.face) != only) continue;
    const Vec3 n = b.scene.polygons[m.receiver].normal;
    const DmFace* face = b.dm->locate(m.point, m.receiver, light);
    const VisibleSource vs = b.oracle->visibleSource(m.point, n, m.receiver, light, VisibleSourceDetail::kLabels);
    std::set<VertexLabel> fl, ol;
    auto collect = [](const VisibleSource& s, std::set<VertexLabel>& out) {
      for (const VisiblePolygon& p : s.polygons) {
        out.insert(p.outer.labels.begin(), p.outer.labels.end());
        for (const VisibleLoop& h : p.holes) out.insert(h.labels.begin(), h.labels.end());
      }
    };
    if (face) collect(face->backprojection.structure(), fl);
    collect(vs, ol);
    std::string onlyFace, onlyOracle;
    std::set<int> feats;
    for (const VertexLabel& l : fl)
      if (!ol.count(l)) onlyFace += ' ' + toString(l);
    for (const VertexLabel& l : ol)
      if (!fl.count(l)) onlyOracle += ' ' + toString(l);
    auto addFeatures = [&](const VertexLabel& l) {
      for (const Feature& f : {l.a, l.b}) {
        const int c = canonical(f);
        if (c != (1 << 30)) feats.insert(c);
      }
    };
    for (const VertexLabel& l : fl)
      if (!ol.count(l)) addFeatures(l);
    for (const VertexLabel& l : ol)
      if (!fl.count(l)) addFeatures(l);
    if (std::getenv("DM_DIAG_FULL") && face)
      std::printf("  FACE:   %s\n  ORACLE: %s\n", structureString(face->backprojection.structure()).c_str(), structureString(vs).c_str());
    std::printf("receiver %d face %d area %.3g at (%.9f %.9f %.9f)\n  face only:%s\n  oracle only:%s\n  features:", m.receiver,
                m.face, m.area, m.point.x, m.point.y, m.point.z, onlyFace.c_str(), onlyOracle.c_str());
    for (int f : feats) {
      std::printf(" %d", f);
      if (f >= 0) {
        const Vec3 a = ctx.vertices[ctx.edges[f].a], c = ctx.vertices[ctx.edges[f].b];
        std::printf("[(%.4f %.4f %.4f)-(%.4f %.4f %.4f)]", a.x, a.y, a.z, c.x, c.y, c.z);
      }
    }
    std::printf("\n");
    // Walk from the face's interior point to the mismatching point: where does the oracle's structure
    // first change (the missing event)?
    if (face) {
      const DmReceiver& rec = b.dm->lights()[0].receivers[b.dm->lights()[0].receiverOf[m.receiver]];
      auto structAt = [&](const Vec3& p) { return b.oracle->visibleSource(p, n, m.receiver, light, VisibleSourceDetail::kLabels); };
      const VisibleSource& want = face->backprojection.structure();
      const Vec3 I = face->interior;
      double good = 0, bad = 1;
      constexpr int kSteps = 64;
      bool leaves = false;
      for (int s = 1; s <= kSteps; ++s) {
        const double t = static_cast<double>(s) / kSteps;
        const Vec3 p = I + (m.point - I) * t;
        if (b.dm->locate(p, m.receiver, light) != face) leaves = true;
        if (!sameStructure(structAt(p), want)) {
          bad = t;
          break;
        }
        good = t;
      }
      if (std::getenv("DM_DIAG_WALK")) {  // the faces the straight path from the interior point crosses
        const DmFace* last = nullptr;
        constexpr int kWalk = 1 << 14;
        for (int s = 0; s <= kWalk; ++s) {
          const double t = static_cast<double>(s) / kWalk;
          const DmFace* f = b.dm->locate(I + (m.point - I) * t, m.receiver, light);
          if (f != last)
            std::printf("    walk t=%.6f face %ld\n", t, f ? static_cast<long>(f - rec.faces.data()) : -1L);
          last = f;
        }
      }
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (good + bad);
        (sameStructure(structAt(I + (m.point - I) * mid), want) ? good : bad) = mid;
      }
      const Vec3 P = I + (m.point - I) * good;
      std::set<VertexLabel> before, after;
      collect(structAt(P), before);
      collect(structAt(I + (m.point - I) * bad), after);
      std::string gone, added;
      feats.clear();
      for (const VertexLabel& l : before)
        if (!after.count(l)) gone += ' ' + toString(l), addFeatures(l);
      for (const VertexLabel& l : after)
        if (!before.count(l)) added += ' ' + toString(l), addFeatures(l);
      if (std::getenv("DM_DIAG_FULL"))
        std::printf("  before: %s\n  after:  %s\n", structureString(structAt(P)).c_str(),
                    structureString(structAt(I + (m.point - I) * bad)).c_str());
      std::printf("  path from interior (%.9f %.9f %.9f)%s: change at (%.12f %.12f %.12f)\n    gone:%s\n    added:%s\n", I.x,
                  I.y, I.z, leaves ? " (leaves the face)" : "", P.x, P.y, P.z, gone.c_str(), added.c_str());
      // DM_DIAG_AT=x,z (y = 0) or x,y,z: list the DM edges near that point instead of the change point
      Vec3 at = P;
      if (const char* a = std::getenv("DM_DIAG_AT")) {
        double c[3] = {0, 0, 0};
        const int got = std::sscanf(a, "%lf,%lf,%lf", &c[0], &c[1], &c[2]);
        at = got == 3 ? Vec3{c[0], c[1], c[2]} : Vec3{c[0], 0, c[1]};
      }
      const auto q = rec.to2D(at);
      for (const DmEdge2& e : rec.edges) {
        const double dx = e.b[0] - e.a[0], dy = e.b[1] - e.a[1];
        const double l2 = dx * dx + dy * dy;
        const double t = l2 > 0 ? std::clamp(((q[0] - e.a[0]) * dx + (q[1] - e.a[1]) * dy) / l2, 0.0, 1.0) : 0;
        const double d = std::hypot(e.a[0] + t * dx - q[0], e.a[1] + t * dy - q[1]);
        if (d > (std::getenv("DM_DIAG_RADIUS") ? std::atof(std::getenv("DM_DIAG_RADIUS")) : 1e-3)) continue;
        std::printf("    DM edge at %.3g: (%.9f %.9f)-(%.9f %.9f)", d, e.a[0], e.a[1], e.b[0], e.b[1]);
        for (int g : e.generators) {
          if (g < 0) {
            std::printf(" boundary");
            continue;
          }
          const DmGenerator& gen = b.dm->lights()[0].events.generators[g];
          std::printf(" %s(%d %d %d)", toString(gen.type), gen.a, gen.b, gen.c);
        }
        std::printf("\n");
      }
    }
    if (const char* sc = std::getenv("DM_DIAG_SCAN")) {
      double x0, x1, z;
      int steps;
      std::sscanf(sc, "%lf,%lf,%lf,%d", &x0, &x1, &z, &steps);
      for (int i = 0; i <= steps; ++i) {
        Vec3 p = m.point;
        p.x = x0 + (x1 - x0) * i / steps;
        p.z = z;
        const DmFace* f = b.dm->locate(p, m.receiver, light);
        std::printf("    scan x=%.9f face %ld: %s\n", p.x, f ? static_cast<long>(f - b.dm->lights()[0].receivers[b.dm->lights()[0].receiverOf[m.receiver]].faces.data()) : -1L,
                    structureString(b.oracle->visibleSource(p, n, m.receiver, light, VisibleSourceDetail::kLabels)).c_str());
      }
    }
    if (const char* g = std::getenv("DM_DIAG_GEN")) {
      const DmLight& L = b.dm->lights()[0];
      const DmReceiver& rec = L.receivers[L.receiverOf[m.receiver]];
      int ga, gb, gc;
      std::sscanf(g, "%d,%d,%d", &ga, &gb, &gc);
      for (const DmEdge2& e : rec.edges)
        for (int gi : e.generators)
          if (gi >= 0 && L.events.generators[gi].a == ga && L.events.generators[gi].b == gb && L.events.generators[gi].c == gc)
            std::printf("    gen edge (%.9f %.9f)-(%.9f %.9f)\n", e.a[0], e.a[1], e.b[0], e.b[1]);
      const auto& tr = L.events.traces[L.receiverOf[m.receiver]];
      for (const DmTrace& t : tr) {
        const DmGenerator& G = L.events.generators[t.generator];
        if (G.a == ga && G.b == gb && G.c == gc)
          std::printf("    trace (%.9f %.9f %.9f)-(%.9f %.9f %.9f)\n", t.a.x, t.a.y, t.a.z, t.b.x, t.b.y, t.b.z);
      }
    }
    // DM_DIAG_POLY=p: the canonical edge ids of occluder polygon p's edges (as the light sees it)
    if (const char* pp = std::getenv("DM_DIAG_POLY")) {
      const int want = std::atoi(pp);
      for (size_t o = 0; o < ctx.occluders.size(); ++o)
        if (ctx.occluders[o].polygon == want) {
          std::printf("  polygon %d edges:", want);
          for (size_t j = 0; j < ctx.occluderEdges[o].size(); ++j) {
            const int e = ctx.occluderEdges[o][j];
            const Vec3 a = ctx.vertices[ctx.edges[e].a], c = ctx.vertices[ctx.edges[e].b];
            std::printf(" %d[(%.4f %.4f %.4f)-(%.4f %.4f %.4f)]", e, a.x, a.y, a.z, c.x, c.y, c.z);
          }
          std::printf("\n");
        }
    }
    // DM_DIAG_DESCRIBE=a,b,c: the tracer's account of that triple (light edges are −1 − i)
    if (const char* d = std::getenv("DM_DIAG_DESCRIBE")) {
      std::array<int, 3> t{};
      if (std::sscanf(d, "%d,%d,%d", &t[0], &t[1], &t[2]) == 3) {
        std::sort(t.begin(), t.end());
        std::printf("  %s", dm::describeTriple(ctx, t, 20000, &m.point).c_str());
      }
    }
    if (!triples) continue;
    std::vector<int> fv(feats.begin(), feats.end());
    for (size_t i = 0; i < fv.size(); ++i)
      for (size_t j = i + 1; j < fv.size(); ++j)
        for (size_t l = j + 1; l < fv.size(); ++l) {
          if (fv[j] < 0) continue;  // at most one light edge
          std::printf("  %s", dm::describeTriple(ctx, {fv[i], fv[j], fv[l]}, 20000, &m.point).c_str());
        }
  }
  return 0;
}

}  // namespace penumbra

namespace penumbra {
int areas() {
  const char* name = std::getenv("DM_DIAG_SCENE");
  if (!name) return usage();
  const int which = std::getenv("DM_DIAG_RECEIVER") ? std::atoi(std::getenv("DM_DIAG_RECEIVER")) : -1;
  Built b;
  b.scene = shippedScene(name);
  b.build(diagOptions());
  for (const DmLight& l : b.dm->lights())
    for (const DmReceiver& r : l.receivers) {
      if (which >= 0 && r.polygon != which) continue;
      double sum = 0;
      for (const DmFace& f : r.faces) sum += f.area;
      std::printf("receiver %d: faces %zu sum %.17g area %.17g\n", r.polygon, r.faces.size(), sum,
                  polygonArea(b.scene.polygons[r.polygon].vertices));
      for (const Vec3& v : b.scene.polygons[r.polygon].vertices) std::printf("  vertex %.17g %.17g %.17g\n", v.x, v.y, v.z);
      if (which >= 0) {
        std::map<int, int> perGen;
        for (const DmTrace& t : l.events.traces[l.receiverOf[r.polygon]]) perGen[t.generator]++;
        for (const auto& [g, c] : perGen)
          if (c > 20)
            std::printf("  generator %d %s(%d %d %d): %d traces\n", g, toString(l.events.generators[g].type), l.events.generators[g].a,
                        l.events.generators[g].b, l.events.generators[g].c, c);
      }
      if (which >= 0) {
        const auto& P = b.scene.polygons[r.polygon];
        const Vec3 c = polygonCentroid(P.vertices);
        for (const DmTrace& t : l.events.traces[l.receiverOf[r.polygon]])
          for (const Vec3& e : {t.a, t.b}) {
            double worst = INFINITY;
            for (size_t q = 0; q < P.vertices.size(); ++q) {
              const Vec3 a = P.vertices[q], bb = P.vertices[(q + 1) % P.vertices.size()];
              Vec3 in = cross(P.normal, bb - a);
              if (dot(in, c - a) < 0) in = -in;
              in = normalize(in);
              worst = std::min(worst, dot(in, e - a));
            }
            if (worst < 1e-9)
              std::printf("  trace end %.3g from the boundary (%s %d %d %d)\n", worst,
                          toString(l.events.generators[t.generator].type), l.events.generators[t.generator].a,
                          l.events.generators[t.generator].b, l.events.generators[t.generator].c);
          }
      }
      if (which >= 0)
        for (size_t k = 0; k < r.faces.size(); ++k)
          if (r.faces[k].area < 1e-9)
            std::printf("  face %zu area %.3g interior %.17g %.17g %.17g\n", k, r.faces[k].area, r.faces[k].interior.x,
                        r.faces[k].interior.y, r.faces[k].interior.z);
    }
  return 0;
}
}  // namespace penumbra

namespace penumbra {
int coplanarTraces() {
  const char* name = std::getenv("DM_DIAG_SCENE");
  if (!name) return usage();
  Scene scene = shippedScene(name);
  const EventSet ev = computeEvents(scene, scene.lights[0], {false});
  for (size_t r = 0; r < ev.traces.size(); ++r) {
    double total = 0;
    int n = 0;
    for (const DmTrace& t : ev.traces[r])
      if (ev.generators[t.generator].type == DmEventType::kDegenerate && ev.generators[t.generator].c == -2) {
        total += length(t.b - t.a);
        ++n;
        if (std::getenv("DM_DIAG_LIST"))
          std::printf("T %d %d %d %.12f %.12f %.12f %.12f %.12f %.12f\n", ev.receivers[r], ev.generators[t.generator].a,
                      ev.generators[t.generator].b, t.a.x, t.a.y, t.a.z, t.b.x, t.b.y, t.b.z);
      }
    std::printf("receiver %d: %d coplanar pieces, length %.9f\n", ev.receivers[r], n, total);
  }
  return 0;
}
}  // namespace penumbra

namespace penumbra {
// DM_DIAG_SCENE=name|path DM_DIAG_POINT=receiver,x,y,z: the oracle's and the face's structure and form
// factor at one point (and both loops instantiated), to see where a backprojection departs from the oracle.
int point() {
  const char* name = std::getenv("DM_DIAG_SCENE");
  const char* at = std::getenv("DM_DIAG_POINT");
  if (!name || !at) return usage();
  Built b;
  b.scene = std::strchr(name, '/') ? loadScene(name) : shippedScene(name);
  b.build(diagOptions());
  int receiver = -1;
  Vec3 x;
  std::sscanf(at, "%d,%lf,%lf,%lf", &receiver, &x.x, &x.y, &x.z);
  const int light = b.scene.lights[0];
  const Vec3 n = b.scene.polygons[receiver].normal;
  const VisibleSource vs = b.oracle->visibleSource(x, n, receiver, light, VisibleSourceDetail::kLabels);
  const DmFace* face = b.dm->locate(x, receiver, light);
  std::printf("oracle F %.17g (unoccluded %.17g): %s\n", vs.formFactor, vs.unoccludedFormFactor, structureString(vs).c_str());
  for (const VisiblePolygon& p : vs.polygons)
    for (size_t i = 0; i < p.outer.points.size(); ++i)
      std::printf("  oracle %s (%.17g %.17g %.17g)\n", toString(p.outer.labels[i]).c_str(), p.outer.points[i].x,
                  p.outer.points[i].y, p.outer.points[i].z);
  if (!face) return 0;
  std::vector<std::vector<Vec3>> loops;
  face->backprojection.instantiate(x, n, loops);
  std::printf("face F %.17g: %s\n", face->backprojection.formFactor(x, n), structureString(face->backprojection.structure()).c_str());
  for (const auto& loop : loops)
    for (const Vec3& p : loop) std::printf("  face (%.17g %.17g %.17g)\n", p.x, p.y, p.z);
  return 0;
}
}  // namespace penumbra

int main(int argc, char** argv) {
  using namespace penumbra;
  const std::string what = argc == 2 ? argv[1] : "";
  if (what == "mismatches") return mismatches();
  if (what == "areas") return areas();
  if (what == "coplanar") return coplanarTraces();
  if (what == "point") return point();
  return usage();
}
