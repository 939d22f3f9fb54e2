// Volume clusters above the input polygons (SolverOptions::clustering): the tree, the cluster-link
// transfer against an exact form factor, energy balance in a closed box, and the growth of the links.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "geometry/form_factor.h"
#include "radiosity/clusters.h"
#include "radiosity/solver.h"
#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

/// The root's two children, the one whose first polygon faces +z (the receiver square at z = 0) first.
std::pair<int, int> upFacingChildFirst(const Scene& s, const ClusterTree& tree) {
  const ClusterNode& root = tree.node(tree.root());
  int a = root.left, b = root.right;
  if (s.polygons[tree.polygons()[tree.node(a).first]].normal.z < 0) std::swap(a, b);
  return {a, b};
}

/// Howell C-11: parallel, directly opposed rectangles a × b at distance c.
double parallelRectangles(double a, double b, double c) {
  const double x = a / c, y = b / c;
  const double x1 = std::sqrt(1 + x * x), y1 = std::sqrt(1 + y * y);
  return 2 / (std::numbers::pi * x * y) *
         (std::log(std::sqrt((1 + x * x) * (1 + y * y) / (1 + x * x + y * y))) + x * y1 * std::atan(x / y1) +
          y * x1 * std::atan(y / x1) - x * std::atan(x) - y * std::atan(y));
}

/// A unit square at height z made of n × n tiles, facing up or down.
void addTiledSquare(Scene& s, double z, bool up, int n, int material) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      addRectZ(s, static_cast<double>(i) / n, static_cast<double>(i + 1) / n, static_cast<double>(j) / n,
               static_cast<double>(j + 1) / n, z, up, material);
}

/// The inside of [0,1]³ with every face tiled n × n (6 n² polygons), reflectance rho; one ceiling tile
/// near the middle emits ke.
Scene tiledBox(double rho, double ke, int n) {
  Scene s;
  const int wall = addMaterial(s, Rgb(rho));
  const int lamp = addMaterial(s, Rgb(rho), Rgb(ke));
  const double t = 1.0 / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a0 = i * t, a1 = (i + 1) * t, b0 = j * t, b1 = (j + 1) * t;
      addRectZ(s, a0, a1, b0, b1, 0, true, wall);
      addRectZ(s, a0, a1, b0, b1, 1, false, (i == n / 2 && j == n / 2) ? lamp : wall);
      addPolygon(s, {{a0, 0, b0}, {a0, 0, b1}, {a1, 0, b1}, {a1, 0, b0}}, wall);  // y = 0, facing +y
      addPolygon(s, {{a0, 1, b0}, {a1, 1, b0}, {a1, 1, b1}, {a0, 1, b1}}, wall);  // y = 1, facing -y
      addPolygon(s, {{0, a0, b0}, {0, a1, b0}, {0, a1, b1}, {0, a0, b1}}, wall);  // x = 0, facing +x
      addPolygon(s, {{1, a0, b0}, {1, a0, b1}, {1, a1, b1}, {1, a1, b0}}, wall);  // x = 1, facing -x
    }
  return s;
}

SolverOptions clusterOptions() {
  SolverOptions o;
  o.bfEps = 1e-3;
  o.minArea = 1e-3;
  o.rays = 16;
  o.tolerance = 1e-6;
  o.maxIterations = 12;
  o.progress = false;
  o.clustering = true;
  return o;
}

TEST(ClusterTree, NodesBoundTheirPolygonsAndPartitionThem) {
  Scene s = tiledBox(0.5, 1.0, 3);
  const ClusterTree tree(s);
  ASSERT_EQ(tree.nodeCount(), 2 * static_cast<int>(s.polygons.size()) - 1);  // a full binary tree
  for (int n = 0; n < tree.nodeCount(); ++n) {
    const ClusterNode& nd = tree.node(n);
    double area = 0;
    for (int k = nd.first; k < nd.first + nd.count; ++k) {
      const Polygon& p = s.polygons[tree.polygons()[k]];
      area += p.area;
      // Every vertex inside the bounding sphere (relative rounding of the half diagonal)
      for (const Vec3& v : p.vertices) EXPECT_LE(length(v - nd.centre), nd.radius * (1 + 1e-12)) << n;
    }
    EXPECT_NEAR(area, nd.area, 1e-12);
    if (nd.isLeaf()) {
      EXPECT_EQ(nd.count, 1);
    } else {
      EXPECT_EQ(tree.node(nd.left).first, nd.first);
      EXPECT_EQ(tree.node(nd.left).count + tree.node(nd.right).count, nd.count);
      EXPECT_EQ(tree.node(nd.left).parent, n);
      EXPECT_EQ(tree.node(nd.right).parent, n);
    }
  }
}

TEST(ClusterTree, FarParallelSquaresTransferTheirFormFactorWithinTheBound) {
  // Two unit squares of 4 × 4 tiles each at distance 10, facing each other: the root's children are the
  // two squares. Their transfer is the mean kernel, F_ab / A_b = F (Howell C-11, 3.1822e-3); the kernel
  // varies by 2 % over the pair (r² from 100 to 102, cosines ≥ 0.99), so 16 stratified pairs give it to
  // well under 1 %. The bound Ω/π of the receiver's sphere (radius 0.707) is larger, as it must be.
  Scene s;
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int recv = addMaterial(s, Rgb(0.5));
  addTiledSquare(s, 10, false, 4, emit);
  addTiledSquare(s, 0, true, 4, recv);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  const ClusterTree tree(s);
  const auto [a, b] = upFacingChildFirst(s, tree);  // a: the receiver square (z = 0)
  ASSERT_EQ(tree.node(a).count, 16);
  ASSERT_GT(s.polygons[tree.polygons()[tree.node(a).first]].normal.z, 0);
  const double exact = parallelRectangles(1, 1, 10);
  long rays = 0;
  const double t = tree.transfer(mesh, caster, a, b, 16, 1, &rays);
  EXPECT_NEAR(t, exact, 0.01 * exact);
  EXPECT_EQ(rays, 16);
  EXPECT_GE(tree.transferBound(a, b), exact);
  // Reversed, the same by symmetry of the pair
  EXPECT_NEAR(tree.transfer(mesh, caster, b, a, 16, 1, nullptr), exact, 0.01 * exact);
}

TEST(ClusterTree, OrientedBoundsHoldTheExactUnoccludedTransferOfRandomNodes) {
  // Four blobs of 24 random parallelograms each (random normals; half of one blob facing down, a
  // "light and ceiling"), every pair of nodes with separated spheres: the exact power b sends onto a
  // with B = 1 on every polygon, P = Σ_i ∫_{A_i} Σ_j F(x → j) dx (Lambert's point form factor, clipped to
  // x's tangent plane, 0 behind j; a 24 × 24 midpoint rule over x), is at most orientedPowerBound and at
  // most A_b × orientedTransferBound, and neither is above the sphere's bound. The midpoint rule's own
  // error is far below the 1 % allowed (its h² error on these smooth integrands: about 1e-4).
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  Rng rng(7);
  const Vec3 centres[4] = {{0, 0, 0}, {3, 0.5, 0}, {0, 2.5, 3}, {6, 1, 5}};
  std::vector<std::array<Vec3, 3>> frames;  // corner, u, v of each parallelogram
  for (int blob = 0; blob < 4; ++blob)
    for (int k = 0; k < 24; ++k) {
      Vec3 n{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
      if (blob == 3) n = k % 2 ? Vec3{0, -1, 0} : Vec3{0.1 * (rng.uniform() - 0.5), -1, 0};
      n = normalize(n);
      const Vec3 t = normalize(cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
      const Vec3 b = cross(n, t);
      const Vec3 c = centres[blob] + Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * 1.2;
      const Vec3 u = t * (0.1 + 0.3 * rng.uniform()), v = (b + t * (rng.uniform() - 0.5)) * (0.1 + 0.3 * rng.uniform());
      addPolygon(s, {c, c + u, c + u + v, c + v}, m);  // counter-clockwise about n = u × v direction
      frames.push_back({c, u, v});
    }
  const ClusterTree tree(s);
  auto exactPower = [&](int a, int b) {
    const ClusterNode& na = tree.node(a);
    const ClusterNode& nb = tree.node(b);
    constexpr int kGrid = 24;
    double sum = 0;
    for (int i = na.first; i < na.first + na.count; ++i) {
      const int pi = tree.polygons()[i];
      const auto& [c, u, v] = frames[pi];
      const Vec3& n = s.polygons[pi].normal;
      for (int gx = 0; gx < kGrid; ++gx)
        for (int gy = 0; gy < kGrid; ++gy) {
          const Vec3 x = c + u * ((gx + 0.5) / kGrid) + v * ((gy + 0.5) / kGrid);
          for (int j = nb.first; j < nb.first + nb.count; ++j) {
            const Polygon& q = s.polygons[tree.polygons()[j]];
            if (dot(q.normal, x - q.vertices[0]) <= 0) continue;  // behind q
            sum += std::max(0.0, pointPolygonFormFactorClipped(x, n, q.vertices)) * s.polygons[pi].area / (kGrid * kGrid);
          }
        }
    }
    return sum;
  };
  int pairs = 0, tight = 0;
  for (int a = 0; a < tree.nodeCount(); ++a)
    for (int b = 0; b < tree.nodeCount(); ++b) {
      const ClusterNode& na = tree.node(a);
      const ClusterNode& nb = tree.node(b);
      if (length(na.centre - nb.centre) <= na.radius + nb.radius || na.count + nb.count > 16) continue;
      if ((a * 31 + b * 17) % 5 != 0) continue;  // a fifth of the pairs (the exact sum is slow)
      const double sphere = tree.transferBound(a, b) * nb.area;
      const double oriented = tree.orientedTransferBound(a, b) * nb.area;
      const double power = tree.orientedPowerBound(a, b, nb.area, nb.axisArea);
      const double exact = exactPower(a, b);
      ASSERT_LE(exact, power * 1.01 + 1e-12) << a << " <- " << b;
      ASSERT_LE(exact, oriented * 1.01 + 1e-12) << a << " <- " << b;
      EXPECT_LE(oriented, sphere * (1 + 1e-12));
      EXPECT_LE(power, sphere * (1 + 1e-12));
      ++pairs;
      if (power < 0.5 * sphere) ++tight;
    }
  EXPECT_GT(pairs, 200);
  // The orientation bites: a real share of the pairs get under half the sphere's bound
  EXPECT_GT(tight, pairs / 4) << tight << " of " << pairs;
}

TEST(ClusterTree, NormalConesHoldEveryPolygonsNormal) {
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const Vec3 c{4 * rng.uniform(), 4 * rng.uniform(), 4 * rng.uniform()};
    // Mostly near-vertical normals, some anywhere: cones of every width
    Vec3 n = k % 3 ? Vec3{0.3 * (rng.uniform() - 0.5), 1, 0.3 * (rng.uniform() - 0.5)}
                   : Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    n = normalize(n);
    const Vec3 t = normalize(cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0})) * 0.2;
    const Vec3 b = cross(n, t);
    addPolygon(s, {c, c + t, c + t + b, c + b}, m);
  }
  const ClusterTree tree(s);
  int narrow = 0;
  for (int k = 0; k < tree.nodeCount(); ++k) {
    const ClusterNode& nd = tree.node(k);
    if (nd.coneAngle < 0.5) ++narrow;
    std::array<double, 6> area{};
    for (int i = nd.first; i < nd.first + nd.count; ++i) {
      const Polygon& p = s.polygons[tree.polygons()[i]];
      if (nd.coneAngle < std::numbers::pi) {  // (acos itself is good to about 1.5e-8 rad next to 1)
        EXPECT_LE(std::acos(std::clamp(dot(p.normal, nd.coneAxis), -1.0, 1.0)), nd.coneAngle + 3e-8) << k;
      }
      const std::array<double, 6> w = axisWeights(p.normal, p.area);
      for (int j = 0; j < 6; ++j) area[j] += w[j];
    }
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(nd.axisArea[j], area[j], 1e-12 * (1 + area[j])) << k;
  }
  EXPECT_GT(narrow, tree.nodeCount() / 4);  // the leaves (angle 0) alone are half the nodes
}

TEST(ClusterTree, SourceSamplesCarryThePolygonsOwnRadiosity) {
  // A source node of two unit squares at z = 10 and 10.5, the lower facing down onto a unit receiver
  // square at z = 0, the upper facing away. The median split puts the receiver alone on one side. With
  // the lower square at B = 1 and the upper at 0, the receiver's mean irradiance is F (Howell C-11,
  // 3.1822e-3). The node-mean transfer is half of it (half the node's area faces away), so
  // Φ_b · transfer with Φ_b = 1 W gives F/2 only if b's radiosity were uniform; the samples name the
  // lower square alone (every pair on the upper one has cos⁺ = 0) with weight A_b · transfer = F. The
  // kernel varies by 2 % over the pair, so 64 stratified pairs give it within 1 %.
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  const int recv = addRectZ(s, 0, 1, 0, 1, 0, true, m);
  const int down = addRectZ(s, 0, 1, 0, 1, 10, false, m);
  addRectZ(s, 0, 1, 0, 1, 10.5, true, m);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  const ClusterTree tree(s);
  const ClusterNode& root = tree.node(tree.root());
  const int a = tree.node(root.left).count == 1 ? root.left : root.right;
  const int b = a == root.left ? root.right : root.left;
  ASSERT_EQ(tree.polygonOf(a), recv);
  ASSERT_EQ(tree.node(b).count, 2);
  const double exact = parallelRectangles(1, 1, 10);
  std::vector<ClusterSample> sources;
  const double t = tree.transfer(mesh, caster, a, b, 64, 1, nullptr, false, &sources);
  EXPECT_NEAR(t, exact / 2, 0.01 * exact / 2);
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_EQ(sources[0].polygon, down);
  EXPECT_NEAR(sources[0].weight, exact, 0.01 * exact);
  EXPECT_NEAR(sources[0].weight, tree.node(b).area * t, 1e-6 * exact);  // float weights
}

TEST(Clustering, ClosedTiledBoxBalancesItsEnergy) {
  // A closed box of 216 tiles, ρ = 0.5, one emitting tile: Σ A B = Φ_e / (1 − ρ). Cluster links carry
  // part of the interreflection (asserted: 10 110 of them), each a 16-sample estimate of its mean
  // kernel, so the balance is that of the estimates: measured −0.12 % (without clustering the solver
  // balances to 0.05 %). 1 % allows for the estimates' seeds; the interreflection is half the power
  // here, so a gather through the tree that lost or doubled a sizeable part of it would fail.
  const double rho = 0.5, ke = 36.0;
  Scene s = tiledBox(rho, ke, 6);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = clusterOptions();
  o.bfEps = 3e-4;
  Solver solver(mesh, caster, o);
  solver.run();
  const double emitted = ke / 36.0;
  EXPECT_NEAR(solver.emittedPower().g, emitted, 1e-12);
  EXPECT_GT(solver.clusterLinks().size(), 0u);
  EXPECT_NEAR(solver.totalPower().g, emitted / (1 - rho), 0.01 * emitted / (1 - rho));
  EXPECT_TRUE(solver.invariants().ok());
}

TEST(Clustering, SameSolutionWhateverTheThreads) {
  // The refinement tests, the cluster pairs' bounds, the cluster links' stay test and the gather over
  // cluster links run in parallel (issue 15, session 15), the decisions and each receiver's sums in a
  // fixed order: one thread and four give the same links and bit-identical radiosities. The box with
  // source frontiers in play (bf_eps low enough that sources have children) and cluster links.
  const Scene s = tiledBox(0.5, 36.0, 6);
  RayCaster caster(s);
  std::vector<Rgb> b[2];
  size_t links[2], clusterLinks[2];
  for (int k = 0; k < 2; ++k) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, k == 0 ? 1 : 4);
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    SolverOptions o = clusterOptions();
    o.bfEps = 3e-4;
    Solver solver(mesh, caster, o);
    solver.run();
    links[k] = solver.links().size();
    clusterLinks[k] = solver.clusterLinks().size();
    for (int e = 0; e < solver.mesh().elementCount(); ++e) b[k].push_back(solver.radiosity(e));
  }
  EXPECT_GT(clusterLinks[0], 0u);
  EXPECT_EQ(links[0], links[1]);
  EXPECT_EQ(clusterLinks[0], clusterLinks[1]);
  ASSERT_EQ(b[0].size(), b[1].size());
  size_t differ = 0;
  for (size_t e = 0; e < b[0].size(); ++e)
    differ += b[0][e].r != b[1][e].r || b[0][e].g != b[1][e].g || b[0][e].b != b[1][e].b ? 1 : 0;
  EXPECT_EQ(differ, 0u);
}

TEST(Clustering, LinksStaySortedAndUniqueAfterEveryRefinement) {
  // The gather reads each receiver's links as one range: after every refinement the element links are
  // sorted by (receiver, source) with no pair twice, whichever way they were merged (in place, or into a
  // new array when they outgrow theirs; issue 15, session 16), and so are the cluster links (compacted in
  // place). Stopped after 1, 2, 3 and 12 iterations, so that every refinement's result is checked.
  const Scene s = tiledBox(0.5, 36.0, 6);
  RayCaster caster(s);
  size_t previous = 0;
  for (int iterations : {1, 2, 3, 12}) {
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    SolverOptions o = clusterOptions();
    o.bfEps = 3e-4;
    o.maxIterations = iterations;
    Solver solver(mesh, caster, o);
    solver.run();
    const std::vector<Link>& links = solver.links();
    ASSERT_FALSE(links.empty());
    size_t bad = 0;
    for (size_t k = 1; k < links.size(); ++k) {
      const Link& a = links[k - 1];
      const Link& b = links[k];
      bad += a.receiver < b.receiver || (a.receiver == b.receiver && a.source < b.source) ? 0 : 1;
    }
    EXPECT_EQ(bad, 0u) << iterations << " iterations";
    const std::vector<ClusterLink>& cl = solver.clusterLinks();
    EXPECT_GT(cl.size(), 0u);
    size_t badClusters = 0;
    for (size_t k = 1; k < cl.size(); ++k)
      badClusters += cl[k - 1].receiver < cl[k].receiver ||
                             (cl[k - 1].receiver == cl[k].receiver && cl[k - 1].source < cl[k].source)
                         ? 0
                         : 1;
    EXPECT_EQ(badClusters, 0u) << iterations << " iterations";
    // Refinement only adds links here (the box's links all carry light): more iterations, at least as many
    EXPECT_GE(links.size(), previous) << iterations << " iterations";
    previous = links.size();
  }
}

TEST(Clustering, EstimateRefinementBalancesItsEnergyWithFewerLinks) {
  // The same box with SolverOptions::ClusterRefinement::kEstimate: pairs stay cluster links by their
  // estimated power rather than the bound, so at most as many links, and the balance within the same 1 %
  // (each kept link carries less than ε_BF; the stored transfer is independent of the test's estimate).
  const double rho = 0.5, ke = 36.0;
  Scene s = tiledBox(rho, ke, 6);
  RayCaster caster(s);
  long links[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    SolverOptions o = clusterOptions();
    o.bfEps = 3e-4;
    o.clusterRefinement = k == 0 ? SolverOptions::ClusterRefinement::kBound : SolverOptions::ClusterRefinement::kEstimate;
    Solver solver(mesh, caster, o);
    solver.run();
    links[k] = static_cast<long>(solver.links().size() + solver.clusterLinks().size());
    const double emitted = ke / 36.0;
    EXPECT_NEAR(solver.totalPower().g, emitted / (1 - rho), 0.01 * emitted / (1 - rho)) << k;
    EXPECT_TRUE(solver.invariants().ok()) << k;
  }
  EXPECT_LE(links[1], links[0]);
}

TEST(ClusterTree, EmittedTransferDrawsTheSourcePointsOnTheEmitterOnly) {
  // A 4 × 4 tiled unit square at height 10 whose one corner tile emits, over a 4 × 4 receiver square:
  // the emitted transfer from the upper square is the mean kernel from that tile alone, which is the
  // transfer from the tile's own leaf node (both over the same receiver; 64 samples, 2 % for the noise of
  // two independent estimates of a kernel that varies by 3 % over the pair).
  Scene s;
  const int wall = addMaterial(s, Rgb(0.5));
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      addRectZ(s, i / 4.0, (i + 1) / 4.0, j / 4.0, (j + 1) / 4.0, 10, false, i == 0 && j == 0 ? emit : wall);
  addTiledSquare(s, 0, true, 4, wall);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  const ClusterTree tree(s);
  const auto [a, b] = upFacingChildFirst(s, tree);  // a: the receiver square (z = 0)
  ASSERT_EQ(tree.node(b).count, 16);
  EXPECT_NEAR(tree.emittedWeight(b), 1.0 / 16, 1e-12);
  EXPECT_EQ(tree.transfer(mesh, caster, a, a, 16, 1, nullptr, true), 0.0);  // no emitter in a
  const double fromTile = tree.transfer(mesh, caster, a, tree.leafOf(0), 64, 1, nullptr);
  const double emitted = tree.transfer(mesh, caster, a, b, 64, 1, nullptr, true);
  EXPECT_NEAR(emitted, fromTile, 0.02 * fromTile);
}

TEST(Clustering, ParallelSquaresMatchHowellC11AsWithoutClustering) {
  // Two polygons: the root's self-link opens into the element links at once, so clustering changes
  // nothing (the same links, the same result to rounding).
  Scene s;
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int recv = addMaterial(s, Rgb(0.5));
  addRectZ(s, 0, 1, 0, 1, 1, false, emit);
  addRectZ(s, 0, 1, 0, 1, 0, true, recv);
  RayCaster caster(s);
  Rgb b[2];
  for (int on = 0; on < 2; ++on) {
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    SolverOptions o = clusterOptions();
    o.bfEps = 1e-4;
    o.clustering = on == 1;
    Solver solver(mesh, caster, o);
    solver.run();
    b[on] = solver.radiosity(mesh.root(1));
    EXPECT_EQ(solver.clusterLinks().size(), 0u);
  }
  EXPECT_NEAR(b[1].g, b[0].g, 1e-12);
  EXPECT_NEAR(b[1].g, 0.5 * 0.199825, 0.01 * 0.5 * 0.199825);  // Howell C-11, as Solver's own test
}

/// A floor of k × k cells of 1 × 1 m, each with a closed 0.3 m box (5 faces) and a 0.2 × 0.2 light at
/// 2 m facing down: 7 polygons per cell.
Scene cells(int k) {
  Scene s;
  const int floor = addMaterial(s, Rgb(0.5));
  const int box = addMaterial(s, Rgb(0.6));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(10.0));
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double x = i, y = j;
      addRectZ(s, x, x + 1, y, y + 1, 0, true, floor);
      const double x0 = x + 0.35, x1 = x + 0.65, y0 = y + 0.35, y1 = y + 0.65, h = 0.3;
      addRectZ(s, x0, x1, y0, y1, h, true, box);
      addPolygon(s, {{x0, y0, 0}, {x1, y0, 0}, {x1, y0, h}, {x0, y0, h}}, box);  // facing -y
      addPolygon(s, {{x1, y1, 0}, {x0, y1, 0}, {x0, y1, h}, {x1, y1, h}}, box);  // facing +y
      addPolygon(s, {{x0, y1, 0}, {x0, y0, 0}, {x0, y0, h}, {x0, y1, h}}, box);  // facing -x
      addPolygon(s, {{x1, y0, 0}, {x1, y1, 0}, {x1, y1, h}, {x1, y0, h}}, box);  // facing +x
      addRectZ(s, x + 0.4, x + 0.6, y + 0.4, y + 0.6, 2, false, lamp);
    }
  return s;
}

TEST(Clustering, InitialLinksGrowAsNLogNNotNSquared) {
  // 4× the polygons (1008 → 4032, one light per cell): all facing pairs would make 16× the links; N log N
  // predicts 4.8×, N^1.5 8×. Measured with clustering: 42 895 → 241 702 links after the first
  // refinement (5.6×; without clustering 242 208 at the smaller size already). 7× is below N^1.5 with room
  // for the estimates' seeds; the smaller grid has proportionally more cells at its border (fewer
  // neighbours), which is why the ratio sits above 4.8.
  long initial[2] = {0, 0};
  long plain[2] = {0, 0};
  for (int size = 0; size < 2; ++size) {
    Scene s = cells(size == 0 ? 12 : 24);
    RayCaster caster(s);
    for (int on = 0; on < 2; ++on) {
      if (on == 0 && size == 1) continue;  // 1792² pairs: the cost this replaces
      Mesh mesh = Mesh::fromScene(s, 1e-2);
      SolverOptions o = clusterOptions();
      o.rays = 4;
      o.bfEps = 5e-2;
      o.maxIterations = 1;
      o.clustering = on == 1;
      Solver solver(mesh, caster, o);
      solver.run();
      ASSERT_FALSE(solver.stats().iterations.empty());
      // The links after the first refinement (element + cluster links).
      const long links = static_cast<long>(solver.links().size() + solver.clusterLinks().size());
      (on ? initial : plain)[size] = links;
    }
  }
  EXPECT_LT(initial[1], 7 * initial[0]) << initial[0] << " -> " << initial[1];
  EXPECT_LT(initial[0], plain[0]) << "clustering links fewer pairs than all pairs";
}

}  // namespace
