// The path tracer against analytic answers, each within kSigmas of its own standard error (sample
// standard deviation / √N over independent samples): a false failure has probability ~0.3 % per check,
// and the seeds are fixed, so a passing test stays passing. Each test also asserts that its σ is small
// against the value, so a check cannot pass by being noisy.
#include "reference/path_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

constexpr double kSigmas = 3;

/// Mean and standard error of a sample.
struct Estimate {
  double mean = 0, sigma = 0;
};

template <class F>
Estimate estimate(int n, F&& sample) {
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = sample(i);
    s += v;
    s2 += v * v;
  }
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, (s2 / n - m * m) / (n - 1.0)))};
}

/// A uniform point of the scene's total area (polygon by area, then uniform in a fan triangle).
PathVertex uniformPoint(const Scene& s, Rng& rng, int only = -1) {
  double total = 0;
  for (int i = 0; i < static_cast<int>(s.polygons.size()); ++i)
    if (only < 0 || i == only) total += s.polygons[i].area;
  double target = rng.uniform() * total;
  int chosen = only;
  for (int i = 0; i < static_cast<int>(s.polygons.size()) && only < 0; ++i) {
    chosen = i;
    if (target < s.polygons[i].area) break;
    target -= s.polygons[i].area;
  }
  const Polygon& p = s.polygons[chosen];
  // Fan triangle by area
  std::vector<double> cdf;
  double a = 0;
  for (size_t k = 1; k + 1 < p.vertices.size(); ++k) {
    a += 0.5 * length(cross(p.vertices[k] - p.vertices[0], p.vertices[k + 1] - p.vertices[0]));
    cdf.push_back(a);
  }
  const double u = rng.uniform() * a;
  size_t t = 0;
  while (t + 1 < cdf.size() && u >= cdf[t]) ++t;
  const double r = std::sqrt(rng.uniform()), v = rng.uniform();
  const Vec3 x = p.vertices[0] * (1 - r) + p.vertices[t + 1] * (r * (1 - v)) + p.vertices[t + 2] * (r * v);
  return PathVertex{chosen, x, p.normal};
}

/// Every polygon of the closed unit box emits Ke and reflects rho: L = Ke / (π (1 − ρ)) at every point.
Scene uniformFurnace(double rho, double ke) {
  Scene s = closedBox(rho, ke);
  for (Material& m : s.materials) m.emission = Rgb(ke);
  s.lights.clear();
  for (int i = 0; i < static_cast<int>(s.polygons.size()); ++i) s.lights.push_back(i);
  return s;
}

Scene loadShipped(const std::string& name) {
  return loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json");
}

void expectWithin(const Estimate& e, double expected, double maxRelativeSigma, const std::string& what) {
  std::printf("  %s: %.6f ± %.6f, expected %.6f (%+.2f σ)\n", what.c_str(), e.mean, e.sigma, expected,
              (e.mean - expected) / e.sigma);
  EXPECT_NEAR(e.mean, expected, kSigmas * e.sigma) << what << ": " << e.mean << " ± " << e.sigma;
  EXPECT_LT(e.sigma, maxRelativeSigma * expected) << what << ": too noisy to mean anything";
}

}  // namespace

TEST(PathTracer, CosineSamplingHasTheCosineDensity) {
  // E[cos θ] under pdf cos/π is 2/3; E[cos² θ] is 1/2
  Rng rng(3);
  const Vec3 n = normalize(Vec3{0.3, -0.4, 0.8});
  const Estimate c = estimate(20000, [&](int) { return dot(sampleCosineHemisphere(n, rng.uniform(), rng.uniform()), n); });
  expectWithin(c, 2.0 / 3.0, 0.01, "E[cos]");
  const Estimate c2 = estimate(20000, [&](int) {
    const double v = dot(sampleCosineHemisphere(n, rng.uniform(), rng.uniform()), n);
    return v * v;
  });
  expectWithin(c2, 0.5, 0.01, "E[cos²]");
}

// The analytic furnace: a closed box whose every face emits Ke and reflects ρ has L = Ke/(π(1−ρ))
// everywhere; ρ = 0.8 needs ~5 bounces on average, so Russian roulette and deep paths are exercised.
TEST(PathTracer, UniformFurnaceIsKeOverOneMinusRho) {
  for (double rho : {0.5, 0.8}) {
    const Scene s = uniformFurnace(rho, 1.0);
    const RayCaster caster(s);
    for (bool nee : {true, false}) {
      PathTracerOptions o;
      o.nextEventEstimation = nee;
      const PathTracer tracer(s, caster, o);
      Rng rng(11);
      const Estimate e = estimate(20000, [&](int) { return tracer.outgoingRadiance(uniformPoint(s, rng), rng).g; });
      expectWithin(e, 1.0 / (std::numbers::pi * (1 - rho)), 0.015,
                   "rho " + std::to_string(rho) + (nee ? " NEE" : " no NEE"));
    }
  }
}

// The energy balance of a closed box lit by one ceiling tile: Σ A B = Φ_e / (1 − ρ), estimated from
// uniform points of the whole surface (B = π L).
TEST(PathTracer, ClosedBoxBalancesEnergy) {
  const double rho = 0.5, ke = 1.0;
  const Scene s = closedBox(rho, ke);
  const RayCaster caster(s);
  const double totalArea = s.totalArea();
  const double expected = ke * (1.0 / 9.0) / (1 - rho) / totalArea;  // mean B over the surface
  for (bool nee : {true, false}) {
    PathTracerOptions o;
    o.nextEventEstimation = nee;
    const PathTracer tracer(s, caster, o);
    Rng rng(5);
    const Estimate e = estimate(80000, [&](int) {
      return std::numbers::pi * tracer.outgoingRadiance(uniformPoint(s, rng), rng).r;
    });
    expectWithin(e, expected, 0.02, nee ? "NEE" : "no NEE");
  }
}

// Howell's configuration factors through one bounce: the receiver (ρ = 0.5, the emitter black, Ke = 1)
// has mean radiosity ρ F12 Ke (equal areas), estimated at uniform receiver points.
TEST(PathTracer, HowellFactorsThroughOneBounce) {
  struct Case {
    const char* scene;
    double f12;
  };
  for (const Case& c : {Case{"parallel_squares", 0.199825}, Case{"perpendicular_squares", 0.200044}}) {
    const Scene s = loadShipped(c.scene);
    int receiver = -1;
    for (int i = 0; i < static_cast<int>(s.polygons.size()); ++i)
      if (!s.isLight(i)) receiver = i;
    ASSERT_GE(receiver, 0);
    const RayCaster caster(s);
    for (bool nee : {true, false}) {
      PathTracerOptions o;
      o.nextEventEstimation = nee;
      const PathTracer tracer(s, caster, o);
      Rng rng(7);
      // Area sampling of the emitter is noisy next to the shared edge of the perpendicular squares
      const Estimate e = estimate(nee ? 100000 : 200000, [&](int) {
        return std::numbers::pi * tracer.outgoingRadiance(uniformPoint(s, rng, receiver), rng).g;
      });
      expectWithin(e, 0.5 * c.f12, 0.015, std::string(c.scene) + (nee ? " NEE" : " no NEE"));
    }
  }
}

// The light hits only front sides: a receiver facing away from the emitter stays black, and so does a
// point behind a one-sided emitter.
TEST(PathTracer, OneSidedReceiversAndEmitters) {
  Scene s;
  const int grey = addMaterial(s, Rgb(0.5));
  const int lamp = addMaterial(s, Rgb(0), Rgb(1));
  const int up = addRectZ(s, 0, 1, 0, 1, 0, true, grey);      // faces the lamp
  const int down = addRectZ(s, 2, 3, 0, 1, 0, false, grey);   // faces away from it
  const int above = addRectZ(s, 0, 1, 0, 1, 2, true, grey);   // above the lamp, behind its back
  addRectZ(s, 0, 3, 0, 1, 1, false, lamp);                    // emits downwards
  const RayCaster caster(s);
  const PathTracer tracer(s, caster);
  Rng rng(1);
  EXPECT_GT(tracer.outgoingRadiance(PathVertex{up, {0.5, 0.5, 0}, {0, 0, 1}}, rng).r, 0);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(tracer.outgoingRadiance(PathVertex{down, {2.5, 0.5, 0}, {0, 0, -1}}, rng).r, 0);
    EXPECT_EQ(tracer.outgoingRadiance(PathVertex{above, {0.5, 0.5, 2}, {0, 0, 1}}, rng).r, 0);
  }
  // Seen from below the lamp shows Ke/π; from above (its back) nothing
  EXPECT_NEAR(tracer.incidentRadiance({2.5, 0.5, 0.5}, {0, 0, 1}, -1, rng).r, 1 / std::numbers::pi, 1e-12);
  EXPECT_EQ(tracer.incidentRadiance({2.5, 0.5, 1.5}, {0, 0, -1}, -1, rng).r, 0);
}
