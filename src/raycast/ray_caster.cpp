#include "raycast/ray_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/timer.h"
#include "geometry/tolerances.h"

namespace penumbra {

namespace {

// Temporary: measurement switches (PENUMBRA_RC_VARIANT="filter,occ,hit").
struct Variant {
  int filter = 0;  // 0 geometry filter, 1 context filter
  int occ = 0;     // 0 packets16, 1 stream1M, 2 single loop
  int hit = 0;     // 0 single loop, 1 packets16
  int counter = 0; // 0 sharded, 1 shared
  int chunk = 256;
  int coherent = 0;
};
Variant variantFromEnv() {
  Variant v;
  if (const char* s = std::getenv("PENUMBRA_RC_VARIANT")) std::sscanf(s, "%d,%d,%d,%d,%d,%d", &v.filter, &v.occ, &v.hit, &v.counter, &v.chunk, &v.coherent);
  return v;
}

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

/// Counter shards, one cache line each, so that threads counting rays do not contend on one line.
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
  double segmentEpsilon = 0;
  double buildSeconds = 0;
  Variant variant;
  std::array<CounterShard, kCounterShards> rays;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void countRays(uint64_t n) {
    if (variant.counter == 1) {
      rays[0].count.fetch_add(n, std::memory_order_relaxed);
      return;
    }
    rays[counterShardOfThisThread()].count.fetch_add(n, std::memory_order_relaxed);
  }

  void initContext(QueryContext& ctx, const IgnorePair* ignore) const {
    rtcInitIntersectContext(&ctx.base);
    ctx.ignore = ignore;
    ctx.polygonOfTriangle = polygonOfTriangle.data();
    if (variant.filter == 1) ctx.base.filter = ignore ? ignoreFilter : nullptr;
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

  Hit closestHit(const Vec3& origin, const Vec3& dir, double tMin, double tMax, int ignore) const {
    PENUMBRA_DCHECK(tMin >= 0, "closestHit: tMin must be >= 0");
    if (!(tMin <= tMax)) return {};
    // Trace one ray, its ignored polygon reached through the context
    const IgnorePair pair{ignore, -1};
    QueryContext ctx;
    initContext(ctx, ignore >= 0 ? &pair : nullptr);
    alignas(16) RTCRayHit rh;
    rayHit(origin, dir, tMin, tMax, rh);
    rtcIntersect1(scene, &ctx.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
    // Report t in units of |dir|, the point in double
    Hit hit;
    hit.polygon = polygonOfTriangle[rh.hit.primID];
    hit.t = rh.ray.tfar;
    hit.point = origin + dir * hit.t;
    return hit;
  }
};

RayCaster::RayCaster(const Scene& scene, const RayCasterOptions& options) : m_impl(std::make_unique<Impl>()) {
  Impl& im = *m_impl;
  im.variant = variantFromEnv();

  // One device per RayCaster: no global state, and the error callback can be set before anything else.
  im.device = rtcNewDevice(nullptr);
  PENUMBRA_CHECK(im.device != nullptr,
                 "rtcNewDevice failed (error " + std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(im.device, embreeError, nullptr);

  // Fan-triangulate every (convex) polygon into one shared vertex and index buffer
  size_t vertexCount = 0, triangleCount = 0;
  for (const Polygon& p : scene.polygons) {
    if (p.vertices.size() < 3) continue;
    vertexCount += p.vertices.size();
    triangleCount += p.vertices.size() - 2;
  }
  im.polygonOfTriangle.reserve(triangleCount);

  im.scene = rtcNewScene(im.device);
  int flags = RTC_SCENE_FLAG_ROBUST;
  if (im.variant.filter == 1) flags |= RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION;
  rtcSetSceneFlags(im.scene, static_cast<RTCSceneFlags>(flags));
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
      if (v.size() < 3) continue;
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
    if (im.variant.filter == 0) {
      rtcSetGeometryIntersectFilterFunction(geom, ignoreFilter);
      rtcSetGeometryOccludedFilterFunction(geom, ignoreFilter);
    }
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
    im.segmentEpsilon = std::fmax(tol::kRayEpsilon * length(b.diagonal()), kRayFloatMargin * largest);
  }
}

RayCaster::~RayCaster() = default;

Hit RayCaster::closestHit(const Vec3& origin, const Vec3& dir, double tMin, double tMax, int ignore) const {
  m_impl->countRays(1);
  return m_impl->closestHit(origin, dir, tMin, tMax, ignore);
}

bool RayCaster::occluded(const Segment& s) const {
  const Impl& im = *m_impl;
  alignas(16) RTCRay ray;
  if (!im.segmentRay(s, ray, 0)) return false;
  m_impl->countRays(1);
  const IgnorePair pair{s.ignoreA, s.ignoreB};
  QueryContext ctx;
  im.initContext(ctx, &pair);
  rtcOccluded1(im.scene, &ctx.base, &ray);
  return ray.tfar < 0;  // Embree sets tfar = -inf on a hit
}

void RayCaster::occluded(std::span<const Segment> segments, std::span<bool> out) const {
  PENUMBRA_CHECK(out.size() == segments.size(), "occluded: output size differs from input size");
  const Impl& im = *m_impl;
  uint64_t cast = 0;
  if (im.variant.occ == 2) {
    for (size_t i = 0; i < segments.size(); ++i) {
      alignas(16) RTCRay ray;
      if (!im.segmentRay(segments[i], ray, 0)) {
        out[i] = false;
        continue;
      }
      ++cast;
      const IgnorePair pair{segments[i].ignoreA, segments[i].ignoreB};
      QueryContext ctx;
      im.initContext(ctx, &pair);
      rtcOccluded1(im.scene, &ctx.base, &ray);
      out[i] = ray.tfar < 0;
    }
    m_impl->countRays(cast);
    return;
  }
  if (im.variant.occ == 1) {
    const size_t kChunk = im.variant.chunk;
    std::vector<IgnorePair> pairs(kChunk);
    std::vector<RTCRay> rays(kChunk);
    for (size_t start = 0; start < segments.size(); start += kChunk) {
      const size_t n = std::min(kChunk, segments.size() - start);
      for (size_t k = 0; k < n; ++k) {
        const Segment& s = segments[start + k];
        pairs[k] = {s.ignoreA, s.ignoreB};
        if (im.segmentRay(s, rays[k], static_cast<unsigned>(k))) {
          ++cast;
        } else {
          rays[k].tnear = 1;
          rays[k].tfar = 0;
          rays[k].id = static_cast<unsigned>(k);
          rays[k].mask = ~0u;
        }
      }
      QueryContext ctx;
      im.initContext(ctx, pairs.data());
      if (im.variant.coherent) ctx.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcOccluded1M(im.scene, &ctx.base, rays.data(), static_cast<unsigned>(n), sizeof(RTCRay));
      for (size_t k = 0; k < n; ++k) out[start + k] = rays[k].tfar < 0;
    }
    m_impl->countRays(cast);
    return;
  }
  // Trace 16-wide packets; lanes of too-short segments are masked out
  constexpr size_t kLanes = 16;
  for (size_t start = 0; start < segments.size(); start += kLanes) {
    const size_t n = std::min(kLanes, segments.size() - start);
    alignas(64) RTCRay16 packet;
    alignas(64) int valid[kLanes];
    IgnorePair pairs[kLanes];
    for (size_t k = 0; k < kLanes; ++k) {
      alignas(16) RTCRay ray;
      valid[k] = 0;
      if (k < n && im.segmentRay(segments[start + k], ray, static_cast<unsigned>(k))) {
        valid[k] = -1;
        pairs[k] = {segments[start + k].ignoreA, segments[start + k].ignoreB};
        ++cast;
      } else {
        ray = RTCRay{};
        ray.tnear = 1;
        ray.tfar = 0;
      }
      packet.org_x[k] = ray.org_x;
      packet.org_y[k] = ray.org_y;
      packet.org_z[k] = ray.org_z;
      packet.tnear[k] = ray.tnear;
      packet.dir_x[k] = ray.dir_x;
      packet.dir_y[k] = ray.dir_y;
      packet.dir_z[k] = ray.dir_z;
      packet.time[k] = 0;
      packet.tfar[k] = ray.tfar;
      packet.mask[k] = ~0u;
      packet.id[k] = static_cast<unsigned>(k);
      packet.flags[k] = 0;
    }
    QueryContext ctx;
    im.initContext(ctx, pairs);
    rtcOccluded16(valid, im.scene, &ctx.base, &packet);
    for (size_t k = 0; k < n; ++k) out[start + k] = valid[k] != 0 && packet.tfar[k] < 0;
  }
  m_impl->countRays(cast);
}

void RayCaster::closestHit(std::span<const Vec3> origins, std::span<const Vec3> dirs, std::span<Hit> out) const {
  PENUMBRA_CHECK(origins.size() == dirs.size() && out.size() == origins.size(),
                 "closestHit: origins, dirs and out differ in size");
  for (size_t i = 0; i < origins.size(); ++i) out[i] = m_impl->closestHit(origins[i], dirs[i], 0, INFINITY, -1);
  m_impl->countRays(origins.size());
}

void RayCaster::closestHit(std::span<const Ray> rays, std::span<Hit> out) const {
  PENUMBRA_CHECK(out.size() == rays.size(), "closestHit: output size differs from input size");
  const Impl& im = *m_impl;
  if (im.variant.hit == 2) {
    const size_t kChunk = im.variant.chunk;
    std::vector<IgnorePair> pairs(kChunk);
    std::vector<RTCRayHit> rh(kChunk);
    for (size_t start = 0; start < rays.size(); start += kChunk) {
      const size_t n = std::min(kChunk, rays.size() - start);
      bool any = false;
      for (size_t k = 0; k < n; ++k) {
        const Ray& r = rays[start + k];
        im.rayHit(r.origin, r.dir, r.tMin, r.tMax, rh[k]);
        rh[k].ray.id = static_cast<unsigned>(k);
        if (!(r.tMin <= r.tMax)) { rh[k].ray.tnear = 1; rh[k].ray.tfar = 0; }
        pairs[k] = {r.ignore, -1};
        any = any || r.ignore >= 0;
      }
      QueryContext ctx;
      im.initContext(ctx, any ? pairs.data() : nullptr);
      rtcIntersect1M(im.scene, &ctx.base, rh.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
      for (size_t k = 0; k < n; ++k) {
        Hit h;
        if (rh[k].hit.geomID != RTC_INVALID_GEOMETRY_ID) {
          const Ray& r = rays[start + k];
          h.polygon = im.polygonOfTriangle[rh[k].hit.primID];
          h.t = rh[k].ray.tfar;
          h.point = r.origin + r.dir * h.t;
        }
        out[start + k] = h;
      }
    }
    m_impl->countRays(rays.size());
    return;
  }
  if (im.variant.hit == 1) {
    constexpr size_t kLanes = 16;
    for (size_t start = 0; start < rays.size(); start += kLanes) {
      const size_t n = std::min(kLanes, rays.size() - start);
      alignas(64) RTCRayHit16 packet;
      alignas(64) int valid[kLanes];
      IgnorePair pairs[kLanes];
      bool any = false;
      for (size_t k = 0; k < kLanes; ++k) {
        alignas(16) RTCRayHit rh;
        valid[k] = 0;
        if (k < n && rays[start + k].tMin <= rays[start + k].tMax) {
          const Ray& r = rays[start + k];
          im.rayHit(r.origin, r.dir, r.tMin, r.tMax, rh);
          valid[k] = -1;
          pairs[k] = {r.ignore, -1};
          any = any || r.ignore >= 0;
        } else {
          rh = RTCRayHit{};
          rh.ray.tnear = 1;
          rh.ray.tfar = 0;
        }
        packet.ray.org_x[k] = rh.ray.org_x;
        packet.ray.org_y[k] = rh.ray.org_y;
        packet.ray.org_z[k] = rh.ray.org_z;
        packet.ray.tnear[k] = rh.ray.tnear;
        packet.ray.dir_x[k] = rh.ray.dir_x;
        packet.ray.dir_y[k] = rh.ray.dir_y;
        packet.ray.dir_z[k] = rh.ray.dir_z;
        packet.ray.time[k] = 0;
        packet.ray.tfar[k] = rh.ray.tfar;
        packet.ray.mask[k] = ~0u;
        packet.ray.id[k] = static_cast<unsigned>(k);
        packet.ray.flags[k] = 0;
        packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      QueryContext ctx;
      im.initContext(ctx, any ? pairs : nullptr);
      rtcIntersect16(valid, im.scene, &ctx.base, &packet);
      for (size_t k = 0; k < n; ++k) {
        Hit h;
        if (valid[k] != 0 && packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) {
          const Ray& r = rays[start + k];
          h.polygon = im.polygonOfTriangle[packet.hit.primID[k]];
          h.t = packet.ray.tfar[k];
          h.point = r.origin + r.dir * h.t;
        }
        out[start + k] = h;
      }
    }
    m_impl->countRays(rays.size());
    return;
  }
  for (size_t i = 0; i < rays.size(); ++i)
    out[i] = im.closestHit(rays[i].origin, rays[i].dir, rays[i].tMin, rays[i].tMax, rays[i].ignore);
  m_impl->countRays(rays.size());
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
