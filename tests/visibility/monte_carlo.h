#pragma once
// Independent references for the visibility tests: Monte Carlo point-to-light form factors (uniform area
// samples, own sampling code) with visibility from the RayCaster or from a plain double-precision
// segment–polygon test, and the ARCHITECTURE §4.2 formulas that place a labelled vertex at a point.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/visible_source.h"

namespace penumbra::testing {

struct Estimate {
  double mean = 0;
  double standardError = 0;
};

enum class McVisibility { kRayCaster, kDoubleSegmentTest };

/// True when the open segment (x, y) meets polygon p (convex, counter-clockwise about its normal). Ends
/// within 1e-9 of the segment's parameter range do not count (the end points lie on the receiver and on
/// the light).
inline bool segmentHitsPolygon(const Vec3& x, const Vec3& y, const Polygon& p) {
  const Vec3& p0 = p.vertices[0];
  const double da = dot(p.normal, x - p0), db = dot(p.normal, y - p0);
  if ((da >= 0 && db >= 0) || (da <= 0 && db <= 0)) return false;
  const double t = da / (da - db);
  if (t < 1e-9 || t > 1 - 1e-9) return false;
  const Vec3 q = x + (y - x) * t;
  const size_t n = p.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = p.vertices[i];
    const Vec3& b = p.vertices[(i + 1) % n];
    if (dot(cross(b - a, q - a), p.normal) < 0) return false;
  }
  return true;
}

/// F(dA_x → visible light) by `samples` points uniform in area on the (convex) light: fan triangle by
/// the area CDF, then uniform in the triangle. Deterministic for a seed (chunked streams, summed in order).
inline Estimate monteCarloFormFactor(const Scene& scene, const RayCaster* caster, const Vec3& x, const Vec3& n,
                                     int receiver, int light, long samples, uint64_t seed, McVisibility mode) {
  const Polygon& lp = scene.polygons[light];
  const std::vector<Vec3>& v = lp.vertices;
  std::vector<double> cdf;
  double area = 0;
  for (size_t k = 1; k + 1 < v.size(); ++k) {
    area += 0.5 * length(cross(v[k] - v[0], v[k + 1] - v[0]));
    cdf.push_back(area);
  }
  constexpr long kChunk = 1 << 14;
  const long chunks = (samples + kChunk - 1) / kChunk;
  std::vector<double> sum(chunks, 0), sumSq(chunks, 0);
  tbb::parallel_for(tbb::blocked_range<long>(0, chunks), [&](const tbb::blocked_range<long>& r) {
    std::vector<Segment> segs;
    std::vector<double> value;
    std::unique_ptr<bool[]> blocked(new bool[kChunk]);
    for (long c = r.begin(); c != r.end(); ++c) {
      Rng rng(seed, static_cast<uint64_t>(c) + 1);
      const long count = std::min(kChunk, samples - c * kChunk);
      segs.clear();
      value.clear();
      for (long s = 0; s < count; ++s) {
        const double pick = rng.uniform() * area;
        size_t k = 0;
        while (k + 1 < cdf.size() && pick >= cdf[k]) ++k;
        double a = rng.uniform(), b = rng.uniform();
        if (a + b > 1) {
          a = 1 - a;
          b = 1 - b;
        }
        const Vec3 y = v[0] + (v[k + 1] - v[0]) * a + (v[k + 2] - v[0]) * b;
        const Vec3 d = y - x;
        const double r2 = lengthSquared(d);
        const double cx = dot(n, d), cy = -dot(lp.normal, d);
        if (!(cx > 0) || !(cy > 0)) continue;
        segs.push_back(Segment{x, y, receiver, light});
        value.push_back(area * cx * cy / (std::numbers::pi * r2 * r2));
      }
      if (mode == McVisibility::kRayCaster) {
        caster->occluded(segs, std::span<bool>(blocked.get(), segs.size()));
      } else {
        for (size_t s = 0; s < segs.size(); ++s) {
          blocked[s] = false;
          for (int p = 0; p < static_cast<int>(scene.polygons.size()) && !blocked[s]; ++p) {
            if (p == receiver || p == light) continue;
            blocked[s] = segmentHitsPolygon(x, segs[s].to, scene.polygons[p]);
          }
        }
      }
      for (size_t s = 0; s < segs.size(); ++s) {
        if (blocked[s]) continue;
        sum[c] += value[s];
        sumSq[c] += value[s] * value[s];
      }
    }
  });
  double total = 0, totalSq = 0;
  for (long c = 0; c < chunks; ++c) {
    total += sum[c];
    totalSq += sumSq[c];
  }
  const double mean = total / samples;
  const double var = std::max(0.0, totalSq / samples - mean * mean);
  return {mean, std::sqrt(var / (samples - 1))};
}

/// The position at point x of a labelled vertex (ARCHITECTURE §4.2), on the plane of light `light`.
inline Vec3 instantiate(const VertexLabel& label, const Scene& scene, int light, const Vec3& x, const Vec3& n) {
  const Polygon& lp = scene.polygons[light];
  const Vec3 ns = lp.normal;
  const double ds = dot(ns, lp.vertices[0]);
  auto onPlane = [&](const Vec3& dir) { return x + dir * ((ds - dot(ns, x)) / dot(ns, dir)); };
  auto vertexOf = [&](const Feature& f, int k) {
    const std::vector<Vec3>& v = scene.polygons[f.polygon].vertices;
    return v[(f.index + k) % v.size()];
  };
  // The plane through x and a line feature, as its normal
  auto planeNormal = [&](const Feature& f) -> Vec3 {
    if (f.type == Feature::Type::kHorizon) return n;
    return cross(vertexOf(f, 0) - x, vertexOf(f, 1) - x);
  };
  switch (label.kind) {
    case VertexLabel::Kind::kSourceVertex: return lp.vertices[label.a.index];
    case VertexLabel::Kind::kOccluderVertex: return onPlane(vertexOf(label.a, 0) - x);
    case VertexLabel::Kind::kSourceEdgeOccluderEdge:
    case VertexLabel::Kind::kHorizon: {
      if (label.a.type == Feature::Type::kSourceEdge) {
        const Vec3 si = vertexOf(label.a, 0), sj = vertexOf(label.a, 1);
        const Vec3 m = planeNormal(label.b);
        const double lambda = dot(m, x - si) / dot(m, sj - si);
        return si + (sj - si) * lambda;
      }
      return onPlane(cross(planeNormal(label.a), planeNormal(label.b)));
    }
    case VertexLabel::Kind::kOccluderEdgeOccluderEdge:
      return onPlane(cross(planeNormal(label.a), planeNormal(label.b)));
    case VertexLabel::Kind::kTrace: break;
  }
  return {NAN, NAN, NAN};
}

}  // namespace penumbra::testing
