// The exact element-to-light classification: its definite answers are proofs, checked against many
// shadow segments, on hand-built cases and seeded random scenes.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "geometry/polygon.h"
#include "raycast/ray_caster.h"
#include "visibility/shaft.h"

using namespace penumbra;

namespace {

int addQuadZ(Scene& s, double x0, double x1, double y0, double y1, double z, bool up, int material) {
  Polygon p;
  p.vertices = up ? std::vector<Vec3>{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}
                  : std::vector<Vec3>{{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}};
  p.normal = normalize(newellNormal(p.vertices));
  p.area = polygonArea(p.vertices);
  p.material = material;
  s.polygons.push_back(p);
  return static_cast<int>(s.polygons.size()) - 1;
}

Scene bigOccluder() {
  Scene s;
  s.materials = {{"light", Rgb(0), Rgb(1)}, {"grey", Rgb(0.5), Rgb(0)}};
  addQuadZ(s, -1, 1, -1, 1, 2, false, 0);      // 0: light facing down
  addQuadZ(s, -2, 2, -2, 2, 1, true, 1);       // 1: occluder, larger than the light
  addQuadZ(s, -20, 20, -20, 20, 0, true, 1);   // 2: floor
  s.lights = {0};
  return s;
}

std::vector<Vec3> squareAt(double cx, double cy, double h) {
  return {{cx - h, cy - h, 0}, {cx + h, cy - h, 0}, {cx + h, cy + h, 0}, {cx - h, cy + h, 0}};
}

TEST(Shaft, HandBuiltCases) {
  const Scene s = bigOccluder();
  EXPECT_EQ(classifyShaft(s, squareAt(0, 0, 0.1), 2, 0), ShaftClass::kOccluded);    // deep umbra
  EXPECT_EQ(classifyShaft(s, squareAt(8, 8, 0.1), 2, 0), ShaftClass::kUnoccluded);  // shaft misses it
  EXPECT_EQ(classifyShaft(s, squareAt(3, 0, 0.5), 2, 0), ShaftClass::kPartial);     // penumbra
  // A large element with corners all in umbra but light in between is not "occluded" (the sampled
  // classification's failure): here the occluder has a gap.
  Scene g;
  g.materials = s.materials;
  addQuadZ(g, -1, 1, -1, 1, 2, false, 0);
  addQuadZ(g, -3, -0.05, -3, 3, 1, true, 1);
  addQuadZ(g, 0.05, 3, -3, 3, 1, true, 1);
  addQuadZ(g, -20, 20, -20, 20, 0, true, 1);
  g.lights = {0};
  EXPECT_EQ(classifyShaft(g, squareAt(0, 0, 0.5), 3, 0), ShaftClass::kPartial);
}

TEST(Shaft, DefiniteAnswersHoldForEverySegment) {
  // Seeded random scenes: random occluding quads between a light and a floor, random floor elements;
  // whenever the classification is definite, 400 random segments element → light agree with it.
  Rng rng(11);
  int definite = 0, partial = 0;
  for (int scene = 0; scene < 20; ++scene) {
    Scene s;
    s.materials = {{"light", Rgb(0), Rgb(1)}, {"grey", Rgb(0.5), Rgb(0)}};
    addQuadZ(s, -1, 1, -1, 1, 3, false, 0);
    addQuadZ(s, -10, 10, -10, 10, 0, true, 1);
    s.lights = {0};
    const int occluders = 1 + static_cast<int>(rng.uniform() * 6);
    for (int k = 0; k < occluders; ++k) {
      const double cx = rng.uniform() * 4 - 2, cy = rng.uniform() * 4 - 2, h = 0.2 + rng.uniform(), z = 0.5 + 2 * rng.uniform();
      addQuadZ(s, cx - h, cx + h, cy - h * (0.5 + rng.uniform()), cy + h, z, rng.uniform() < 0.5, 1);
    }
    const RayCaster caster(s);
    for (int e = 0; e < 30; ++e) {
      const auto el = squareAt(rng.uniform() * 10 - 5, rng.uniform() * 10 - 5, 0.05 + 0.5 * rng.uniform());
      const ShaftClass c = classifyShaft(s, el, 1, 0);
      if (c == ShaftClass::kPartial) {
        ++partial;
        continue;
      }
      ++definite;
      for (int k = 0; k < 400; ++k) {
        const double u = rng.uniform(), v = rng.uniform();
        const Vec3 a = el[0] * ((1 - u) * (1 - v)) + el[1] * (u * (1 - v)) + el[2] * (u * v) + el[3] * ((1 - u) * v);
        const Vec3 b{rng.uniform() * 2 - 1, rng.uniform() * 2 - 1, 3};
        const bool blocked = caster.occluded(Segment{a, b, 1, 0});
        ASSERT_EQ(blocked, c == ShaftClass::kOccluded) << "scene " << scene << " element " << e;
      }
    }
  }
  EXPECT_GT(definite, 100);
  EXPECT_GT(partial, 20);
}

}  // namespace
