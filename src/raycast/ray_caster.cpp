#include "raycast/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/timer.h"
#include "geometry/tolerances.h"

namespace penumbra {

namespace {

/// The polygons a query must not report, for one ray.
struct IgnorePair {
  int a = -1;
  int b = -1;
};

/// Per-query data reaching the filter function. Embree passes the context pointer it was given to the
/// callbacks unchanged, so extending RTCIntersectContext by placing it first is the documented way to
/// attach per-query data (rtcInitIntersectContext(3)). Rays find their pair through RTCRay::id, which
/// Embree keeps even when it reorders rays inside packets or streams.
struct QueryContext {
  RTCIntersectContext base;
  const IgnorePair* ignore = nullptr;
  const int* polygonOfTriangle = nullptr;
};
static_assert(std::is_standard_layout_v<QueryContext>, "the context must start with RTCIntersectContext");

/// Rejects candidate hits on the polygons the ray ignores. Idempotent: with RTC_BUILD_QUALITY_HIGH
/// (spatial splits) Embree may report the same triangle more than once.
void ignoreFilter(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const QueryContext*>(args->context);
  if (ctx->ignore == nullptr) return;
  const unsigned n = args->N;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] == 0) continue;
    const int polygon = ctx->polygonOfTriangle[RTCHitN_primID(args->hit, n, i)];
    const IgnorePair& pair = ctx->ignore[RTCRayN_id(args->ray, n, i)];
    if (polygon == pair.a || polygon == pair.b) args->valid[i] = 0;
  }
}

void embreeError(void*, RTCError code, const char* message) {
  PENUMBRA_CHECK(code == RTC_ERROR_NONE,
                 "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : ""));
}

/// Batched occlusion traces rtcOccluded1M streams of this many rays. Measured on the synthetic box field
/// of bench/raycast_bench.cpp (11k triangles, shadow rays floor → light; one thread, CPU time, A/B runs
/// interleaved in one process because the machine is noisy): streams 7.4 M rays/s, 16-wide packets
/// (rtcOccluded16) 6.4 M/s, a loop of rtcOccluded1 6.2 M/s; chunks of 256 to 4096 rays within 3% of each
/// other; RTC_INTERSECT_CONTEXT_FLAG_COHERENT 3× slower for these rays; the per-geometry filter and a
/// context filter (RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION) equally fast. 512 rays keep the chunk (24 KB)
/// on the stack of any worker thread.
constexpr size_t kStreamChunk = 512;

/// Counter shards, one cache line each, so that threads counting single rays do not contend on one line
/// (a shared line costs a cross-core transfer per query on many-core machines; on the 2 cores here shared
/// and sharded measured the same). Threads take shards round-robin on their first count.
constexpr int kCounterShards = 16;
struct alignas(64) CounterShard {
  std::atomic<uint64_t> count{0};
};

int counterShardOfThisThread() {
  static std::atomic<int> nextShard{0};
  thread_local int shard = -1;
  if (shard < 0) shard = nextShard.fetch_add(1, std::memory_order_relaxed) % kCounterShards;
  return shard;
}

float toFloat(double v) { return static_cast<float>(v); }

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int> polygonOfTriangle;
  /// Two-sided surfaces (Polygon::twin) are traced once, as the side with the lower index: `surface[p]`
  /// is that index for either side, `twin[p]` the other side (-1 for one-sided faces).
  std::vector<int> surface;
  std::vector<int> twin;
  std::vector<Vec3> normal;
  double segmentEpsilon = 0;
  double buildSeconds = 0;
  std::array<CounterShard, kCounterShards> rays;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void countRays(uint64_t n) {
    rays[counterShardOfThisThread()].count.fetch_add(n, std::memory_order_relaxed);
  }

  /// The ignored polygons as the surfaces the BVH holds (either side of a two-sided surface ignores both).
  IgnorePair ignorePair(int a, int b) const {
    return {a >= 0 ? surface[a] : -1, b >= 0 ? surface[b] : -1};
  }

  void initContext(QueryContext& ctx, const IgnorePair* ignore) const {
    rtcInitIntersectContext(&ctx.base);
    ctx.ignore = ignore;
    ctx.polygonOfTriangle = polygonOfTriangle.data();
  }

  /// Embree ray of the open segment s (minus the end margins), or false when the segment is too short
  /// to hold anything. The margin is absolute; as dir = to - from, the parametric margin is eps / |dir|.
  bool segmentRay(const Segment& s, RTCRay& ray, unsigned id) const {
    const Vec3 d = s.to - s.from;
    const double len = length(d);
    const double epsT = segmentEpsilon / len;
    if (!(epsT < 0.5)) return false;  // also rejects len == 0 and NaN
    ray.org_x = toFloat(s.from.x);
    ray.org_y = toFloat(s.from.y);
    ray.org_z = toFloat(s.from.z);
    ray.dir_x = toFloat(d.x);
    ray.dir_y = toFloat(d.y);
    ray.dir_z = toFloat(d.z);
    ray.tnear = toFloat(epsT);
    ray.tfar = toFloat(1 - epsT);
    ray.time = 0;
    ray.mask = ~0u;
    ray.id = id;
    ray.flags = 0;
    return true;
  }

  void rayHit(const Vec3& origin, const Vec3& dir, double tMin, double tMax, RTCRayHit& rh) const {
    rh.ray.org_x = toFloat(origin.x);
    rh.ray.org_y = toFloat(origin.y);
    rh.ray.org_z = toFloat(origin.z);
    rh.ray.dir_x = toFloat(dir.x);
    rh.ray.dir_y = toFloat(dir.y);
    rh.ray.dir_z = toFloat(dir.z);
    rh.ray.tnear = toFloat(tMin);
    rh.ray.tfar = toFloat(tMax);
    rh.ray.time = 0;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  }

  /// The closest hit; adds 1 to `cast` when a ray was traced (not for an empty range).
  Hit closestHit(const Vec3& origin, const Vec3& dir, double tMin, double tMax, int ignore, uint64_t& cast) const {
    PENUMBRA_DCHECK(tMin >= 0, "closestHit: tMin must be >= 0");
    if (!(tMin <= tMax)) return {};
    ++cast;
    // Trace one ray, its ignored polygon reached through the context
    const IgnorePair pair = ignorePair(ignore, -1);
    QueryContext ctx;
    initContext(ctx, ignore >= 0 ? &pair : nullptr);
    alignas(16) RTCRayHit rh;
    rayHit(origin, dir, tMin, tMax, rh);
    rtcIntersect1(scene, &ctx.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
    // Report t in units of |dir|, the point in double
    Hit hit;
    hit.polygon = polygonOfTriangle[rh.hit.primID];
    // A two-sided surface is hit on the side facing the ray's origin
    if (twin[hit.polygon] >= 0 && dot(normal[hit.polygon], dir) > 0) hit.polygon = twin[hit.polygon];
    hit.t = rh.ray.tfar;
    hit.point = origin + dir * hit.t;
    return hit;
  }
};

RayCaster::RayCaster(const Scene& scene, const RayCasterOptions& options) : m_impl(std::make_unique<Impl>()) {
  Impl& im = *m_impl;

  // One device per RayCaster: no global state to initialise or tear down, and the error callback is
  // installed before anything else. Embree's build uses the process-wide TBB scheduler either way.
  im.device = rtcNewDevice(nullptr);
  PENUMBRA_CHECK(im.device != nullptr,
                 "rtcNewDevice failed (error " + std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(im.device, embreeError, nullptr);

  // Each two-sided surface once, as its side with the lower index
  const int polygonCount = static_cast<int>(scene.polygons.size());
  for (int p = 0; p < polygonCount; ++p) {
    const int t = scene.polygons[p].twin;
    PENUMBRA_CHECK(t < 0 || (t < polygonCount && scene.polygons[t].twin == p), "twin polygons must name each other");
    im.surface.push_back(t >= 0 ? std::min(p, t) : p);
    im.twin.push_back(t);
    im.normal.push_back(scene.polygons[p].normal);
  }

  // Fan-triangulate every (convex) polygon into one shared vertex and index buffer
  size_t vertexCount = 0, triangleCount = 0;
  for (int pi = 0; pi < polygonCount; ++pi) {
    const Polygon& p = scene.polygons[pi];
    if (p.vertices.size() < 3 || im.surface[pi] != pi) continue;
    vertexCount += p.vertices.size();
    triangleCount += p.vertices.size() - 2;
  }
  im.polygonOfTriangle.reserve(triangleCount);

  im.scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  if (triangleCount > 0) {
    RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertexCount));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                    3 * sizeof(unsigned), triangleCount));
    unsigned base = 0;
    for (size_t pi = 0; pi < scene.polygons.size(); ++pi) {
      const std::vector<Vec3>& v = scene.polygons[pi].vertices;
      if (v.size() < 3 || im.surface[pi] != static_cast<int>(pi)) continue;
      for (const Vec3& q : v) {
        *vertices++ = toFloat(q.x);
        *vertices++ = toFloat(q.y);
        *vertices++ = toFloat(q.z);
      }
      for (unsigned i = 1; i + 1 < v.size(); ++i) {
        *indices++ = base;
        *indices++ = base + i;
        *indices++ = base + i + 1;
        im.polygonOfTriangle.push_back(static_cast<int>(pi));
      }
      base += static_cast<unsigned>(v.size());
    }
    // Ignored polygons are rejected by a filter that reads the per-query context
    rtcSetGeometryIntersectFilterFunction(geom, ignoreFilter);
    rtcSetGeometryOccludedFilterFunction(geom, ignoreFilter);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(im.scene, geom);
    rtcReleaseGeometry(geom);
  }

  // Build the BVH
  Timer timer;
  rtcCommitScene(im.scene);
  im.buildSeconds = timer.seconds();

  // Segment margin: the scene-relative tolerance, but never below what float rounding can displace
  Bounds3 b = scene.bounds();
  if (options.segmentEpsilon >= 0) {
    im.segmentEpsilon = options.segmentEpsilon;
  } else if (!b.empty()) {
    const Vec3 magnitude = componentMax(Vec3{std::fabs(b.lo.x), std::fabs(b.lo.y), std::fabs(b.lo.z)},
                                        Vec3{std::fabs(b.hi.x), std::fabs(b.hi.y), std::fabs(b.hi.z)});
    const double largest = std::fmax(magnitude.x, std::fmax(magnitude.y, magnitude.z));
    im.segmentEpsilon = std::fmax(tol::kRayEpsilon * length(b.diagonal()), tol::kRayFloatMargin * largest);
  }
}

RayCaster::~RayCaster() = default;

Hit RayCaster::closestHit(const Vec3& origin, const Vec3& dir, double tMin, double tMax, int ignore) const {
  uint64_t cast = 0;
  const Hit hit = m_impl->closestHit(origin, dir, tMin, tMax, ignore, cast);
  if (cast > 0) m_impl->countRays(cast);
  return hit;
}

bool RayCaster::occluded(const Segment& s) const {
  const Impl& im = *m_impl;
  alignas(16) RTCRay ray;
  if (!im.segmentRay(s, ray, 0)) return false;
  m_impl->countRays(1);
  const IgnorePair pair = im.ignorePair(s.ignoreA, s.ignoreB);
  QueryContext ctx;
  im.initContext(ctx, s.ignoreA >= 0 || s.ignoreB >= 0 ? &pair : nullptr);
  rtcOccluded1(im.scene, &ctx.base, &ray);
  return ray.tfar < 0;  // Embree sets tfar = -inf on a hit
}

void RayCaster::occluded(std::span<const Segment> segments, std::span<bool> out) const {
  PENUMBRA_CHECK(out.size() == segments.size(), "occluded: output size differs from input size");
  const Impl& im = *m_impl;
  uint64_t cast = 0;
  // Trace chunks as Embree ray streams; too-short segments become inactive rays (tnear > tfar)
  for (size_t start = 0; start < segments.size(); start += kStreamChunk) {
    const size_t n = std::min(kStreamChunk, segments.size() - start);
    std::array<IgnorePair, kStreamChunk> pairs;
    std::array<RTCRay, kStreamChunk> rays;
    for (size_t k = 0; k < n; ++k) {
      const Segment& s = segments[start + k];
      const unsigned id = static_cast<unsigned>(k);
      pairs[k] = im.ignorePair(s.ignoreA, s.ignoreB);
      if (im.segmentRay(s, rays[k], id)) {
        ++cast;
      } else {
        rays[k] = RTCRay{};
        rays[k].tnear = 1;
        rays[k].tfar = 0;
        rays[k].id = id;
      }
    }
    QueryContext ctx;
    im.initContext(ctx, pairs.data());
    rtcOccluded1M(im.scene, &ctx.base, rays.data(), static_cast<unsigned>(n), sizeof(RTCRay));
    for (size_t k = 0; k < n; ++k) out[start + k] = rays[k].tfar < 0;  // inactive rays keep tfar = 0
  }
  m_impl->countRays(cast);
}

void RayCaster::closestHit(std::span<const Vec3> origins, std::span<const Vec3> dirs, std::span<Hit> out) const {
  PENUMBRA_CHECK(origins.size() == dirs.size() && out.size() == origins.size(),
                 "closestHit: origins, dirs and out differ in size");
  uint64_t cast = 0;
  for (size_t i = 0; i < origins.size(); ++i) out[i] = m_impl->closestHit(origins[i], dirs[i], 0, INFINITY, -1, cast);
  m_impl->countRays(cast);
}

void RayCaster::closestHit(std::span<const Ray> rays, std::span<Hit> out) const {
  PENUMBRA_CHECK(out.size() == rays.size(), "closestHit: output size differs from input size");
  const Impl& im = *m_impl;
  // A loop over single rays: measured as fast as rtcIntersect1M streams and ~5% faster than 16-wide
  // packets for rays leaving surfaces in random directions (measured like kStreamChunk).
  uint64_t cast = 0;
  for (size_t i = 0; i < rays.size(); ++i)
    out[i] = im.closestHit(rays[i].origin, rays[i].dir, rays[i].tMin, rays[i].tMax, rays[i].ignore, cast);
  m_impl->countRays(cast);
}

uint64_t RayCaster::raysCast() const {
  uint64_t total = 0;
  for (const CounterShard& s : m_impl->rays) total += s.count.load(std::memory_order_relaxed);
  return total;
}

double RayCaster::segmentEpsilon() const { return m_impl->segmentEpsilon; }
int RayCaster::triangleCount() const { return static_cast<int>(m_impl->polygonOfTriangle.size()); }
double RayCaster::buildSeconds() const { return m_impl->buildSeconds; }

}  // namespace penumbra
