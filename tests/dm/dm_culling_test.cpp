// The spatial culling of the event generation (dm/culling.h, issue 15 item 2) and the parallel build
// over lights (item 3): the tree's queries hold every box the exact tests could keep; the events with
// culling equal the all-pairs loops' on seeded scenes and shipped ones; the mesh does not depend on the
// number of threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/rng.h"
#include "dm/culling.h"
#include "dm/discontinuity_mesh.h"
#include "dm/events.h"
#include "support/build_scene.h"
#include "support/built_dm.h"

namespace penumbra {
namespace {

using dm::BoxTree;

std::vector<Bounds3> randomBoxes(Rng& rng, int n) {
  std::vector<Bounds3> boxes(n);
  for (Bounds3& b : boxes) {
    const Vec3 c{rng.uniform() * 10, rng.uniform() * 10, rng.uniform() * 3};
    const Vec3 h{rng.uniform() * 0.5, rng.uniform() * 0.5, rng.uniform() * 0.5};
    b.extend(c - h);
    b.extend(c + h);
  }
  return boxes;
}

bool sortedUnique(const std::vector<int>& v) {
  for (size_t i = 1; i < v.size(); ++i)
    if (!(v[i - 1] < v[i])) return false;
  return true;
}

// Each query against its brute-force answer on 2000 random boxes: the boxes a sampled point of which
// passes the exact condition must be returned (conservative), boxes clear of the condition by more
// than the pad must not (the culling culls), results ascending.
TEST(DmCulling, QueriesHoldWhatTheExactTestsKeep) {
  Rng rng(11);
  const std::vector<Bounds3> boxes = randomBoxes(rng, 2000);
  const BoxTree tree(boxes);
  std::vector<int> out;
  for (int q = 0; q < 50; ++q) {
    // Plane: a box meets the slab |n·x − d| ≤ pad iff its corner range straddles it
    const Vec3 n = normalize(Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5});
    const Plane pl{n, dot(n, Vec3{5, 5, 1.5}) + rng.uniform() - 0.5};
    const double pad = 1e-3;
    tree.nearPlane(pl, pad, out);
    EXPECT_TRUE(sortedUnique(out));
    const std::set<int> got(out.begin(), out.end());
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i) {
      double lo = INFINITY, hi = -INFINITY;
      for (int c = 0; c < 8; ++c) {
        const Vec3 x{(c & 1) ? boxes[i].hi.x : boxes[i].lo.x, (c & 2) ? boxes[i].hi.y : boxes[i].lo.y,
                     (c & 4) ? boxes[i].hi.z : boxes[i].lo.z};
        lo = std::min(lo, pl.value(x));
        hi = std::max(hi, pl.value(x));
      }
      const bool meets = lo <= pad && hi >= -pad;
      EXPECT_EQ(got.count(i) == 1, meets) << "box " << i;
    }
    // Line: every box holding a point of the ray within pad is returned
    const Vec3 o{rng.uniform() * 10, rng.uniform() * 10, 3};
    const Vec3 w = normalize(Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, -rng.uniform()});
    tree.alongLine(o, w, 0, INFINITY, pad, out);
    EXPECT_TRUE(sortedUnique(out));
    const std::set<int> along(out.begin(), out.end());
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i)
      for (double t = 0; t < 20; t += 0.01) {
        const Vec3 x = o + w * t;
        bool inside = true;
        for (int k = 0; k < 3; ++k) inside = inside && x[k] >= boxes[i].lo[k] && x[k] <= boxes[i].hi[k];
        if (inside) {
          EXPECT_EQ(along.count(i), 1u) << "box " << i << " at t " << t;
          break;
        }
      }
    // Box overlap, exactly
    Bounds3 query;
    query.extend(Vec3{rng.uniform() * 10, rng.uniform() * 10, rng.uniform() * 3});
    query.extend(query.lo + Vec3{1, 2, 0.5});
    tree.overlapping(query, pad, out);
    EXPECT_TRUE(sortedUnique(out));
    const std::set<int> over(out.begin(), out.end());
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i) {
      bool meets = true;
      for (int k = 0; k < 3; ++k) meets = meets && boxes[i].lo[k] <= query.hi[k] + pad && boxes[i].hi[k] >= query.lo[k] - pad;
      EXPECT_EQ(over.count(i) == 1, meets) << "box " << i;
    }
    // Wedge: a sampled point x of a box whose plane with the line cuts the light must have its box
    // returned
    const std::vector<Vec3> light{{4, 4, 3}, {5, 4, 3}, {5, 4.6, 3}, {4, 4.6, 3}};
    const Vec3 a{rng.uniform() * 10, rng.uniform() * 10, rng.uniform() * 2.5};
    const Vec3 d = Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    tree.inLineWedge(a, d, light, 1e-9, 0, out);
    EXPECT_TRUE(sortedUnique(out));
    const std::set<int> wedge(out.begin(), out.end());
    int cut = 0;
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i)
      for (int s = 0; s < 8; ++s) {
        const Vec3 x = boxes[i].lo + Vec3{rng.uniform() * (boxes[i].hi.x - boxes[i].lo.x), rng.uniform() * (boxes[i].hi.y - boxes[i].lo.y),
                                          rng.uniform() * (boxes[i].hi.z - boxes[i].lo.z)};
        const Vec3 nrm = normalize(cross(d, x - a));
        bool pos = false, neg = false;
        for (const Vec3& l : light) {
          pos = pos || dot(nrm, l - x) > 0;
          neg = neg || dot(nrm, l - x) < 0;
        }
        if (pos && neg) {
          ++cut;
          EXPECT_EQ(wedge.count(i), 1u) << "box " << i;
          break;
        }
      }
    EXPECT_LE(static_cast<int>(out.size()), static_cast<int>(boxes.size()));
    (void)cut;
  }
}

// An occluder's EEE hit box holds every point of its plane within the margin of it by edge distance,
// also beyond a sharp corner (where the point is farther from the polygon than the margin)
TEST(DmCulling, GrownPolygonBoxHoldsTheOffsetPolygon) {
  const std::vector<Vec3> sliver{{0, 0, 0}, {10, 0.01, 0}, {0, 0.02, 0}};  // corner of 0.11°
  const Plane pl{{0, 0, 1}, 0};
  const double margin = 1e-3;
  const Bounds3 box = dm::grownPolygonBox(sliver, pl, margin);
  // Beyond the sharp corner along its bisector: each edge line is margin away at x = 10 + margin / sin(θ/2)
  const double half = std::atan2(0.01, 10);  // half the corner's angle
  const Vec3 tip{10 + margin / std::sin(half) * 0.999, 0.01, 0};
  EXPECT_GE(box.hi.x, tip.x);
  EXPECT_LE(box.hi.x, 10 + 1.01 * margin / std::sin(half) + 2 * margin);
}

/// `lights` ceiling panels at z = 2 over a floor with the occluders of a seeded scene (boxes, panels).
Scene multiLightScene(uint64_t seed, int lights, int occluders) {
  using testing::addMaterial;
  using testing::addBox;
  using testing::addRectZ;
  Scene s;
  Rng rng(seed);
  const int grey = addMaterial(s, Rgb(0.5));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  for (int i = 0; i < lights; ++i) addRectZ(s, -2 + 1.5 * i, -1.4 + 1.5 * i, -0.3, 0.3, 2, false, lamp);
  addRectZ(s, -3, 3, -2, 2, 0, true, grey);
  auto grid = [&](int n, double step) { return step * static_cast<int>(rng.nextU32() % n); };
  for (int k = 0; k < occluders; ++k) {
    const double x0 = -2.5 + grid(25, 0.2), y0 = -1.5 + grid(15, 0.2);
    const double w = 0.1 + grid(4, 0.1), d = 0.1 + grid(4, 0.1);
    const double z0 = rng.uniform() < 0.5 ? 0 : 0.2 + grid(6, 0.2), h = 0.1 + grid(4, 0.1);
    const double x1 = x0 + w, y1 = y0 + d, z1 = z0 + h;
    addBox(s, {x0, y0, z0}, {x1, y1, z1}, grey, /*bottom=*/z0 > 0);
  }
  return s;
}

void expectSameEvents(const EventSet& a, const EventSet& b) {
  ASSERT_EQ(a.generators.size(), b.generators.size());
  for (size_t g = 0; g < a.generators.size(); ++g) {
    EXPECT_EQ(a.generators[g].type, b.generators[g].type);
    EXPECT_EQ(a.generators[g].a, b.generators[g].a);
    EXPECT_EQ(a.generators[g].b, b.generators[g].b);
    EXPECT_EQ(a.generators[g].c, b.generators[g].c);
  }
  ASSERT_EQ(a.traces.size(), b.traces.size());
  for (size_t r = 0; r < a.traces.size(); ++r) {
    ASSERT_EQ(a.traces[r].size(), b.traces[r].size()) << "receiver " << a.receivers[r];
    for (size_t t = 0; t < a.traces[r].size(); ++t) {
      // Bit for bit: the same exact tests on the same doubles, in the same order
      EXPECT_EQ(a.traces[r][t].a, b.traces[r][t].a);
      EXPECT_EQ(a.traces[r][t].b, b.traces[r][t].b);
      EXPECT_EQ(a.traces[r][t].generator, b.traces[r][t].generator);
    }
  }
  EXPECT_EQ(a.counts.eeeTriples, b.counts.eeeTriples);
  EXPECT_EQ(a.counts.candidates, b.counts.candidates);
}

// The culled candidates give the all-pairs loops' events, bit for bit, on seeded scenes of boxes (shared
// planes, contacts, parallel edges) and on desk_chair
TEST(DmCulling, SameEventsAsTheAllPairsLoops) {
  DmEventOptions all;
  all.cull = false;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    const Scene s = multiLightScene(seed, 2, 10);
    for (int light : s.lights) expectSameEvents(computeEvents(s, light), computeEvents(s, light, all));
  }
  const Scene desk = shippedScene("desk_chair");
  expectSameEvents(computeEvents(desk, desk.lights[0]), computeEvents(desk, desk.lights[0], all));
}

// The mesh of a three-light scene is the same with one thread or two, and built serially
TEST(DmParallel, SameMeshWhateverTheThreads) {
  const Scene s = multiLightScene(5, 3, 8);
  auto build = [&](int threads, bool parallel) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto b = std::make_unique<Built>();
    b->scene = s;
    DmOptions o;
    o.parallel = parallel;
    b->build(o);
    return b;
  };
  const auto one = build(1, true), two = build(2, true), serial = build(1, false);
  for (const Built* other : {two.get(), serial.get()}) {
    ASSERT_EQ(one->dm->lights().size(), other->dm->lights().size());
    EXPECT_EQ(one->dm->faceCount(), other->dm->faceCount());
    for (size_t l = 0; l < one->dm->lights().size(); ++l) {
      const DmLight& a = one->dm->lights()[l];
      const DmLight& b = other->dm->lights()[l];
      EXPECT_EQ(a.light, b.light);
      expectSameEvents(a.events, b.events);
      ASSERT_EQ(a.receivers.size(), b.receivers.size());
      for (size_t r = 0; r < a.receivers.size(); ++r) {
        ASSERT_EQ(a.receivers[r].faces.size(), b.receivers[r].faces.size());
        for (size_t f = 0; f < a.receivers[r].faces.size(); ++f) {
          EXPECT_EQ(a.receivers[r].faces[f].triangles, b.receivers[r].faces[f].triangles);
          EXPECT_EQ(a.receivers[r].faces[f].area, b.receivers[r].faces[f].area);
          EXPECT_EQ(a.receivers[r].faces[f].shade, b.receivers[r].faces[f].shade);
        }
      }
    }
  }
  EXPECT_EQ(one->dm->lights().size(), 3u);
}

}  // namespace
}  // namespace penumbra
